//! Calculations: the evaluator behind aircraft defined as data.
//!
//! An aircraft definition file (native or DAVE-ML) is compiled once, at load, into a
//! [`Program`]: a straight list of three-address operations ([`Op`]) over a register file of
//! scalars, with N-dimensional gridded tables ([`TableDef`]) located once per breakpoint set
//! ([`BreakpointSet`]). Evaluating it is a single pass over the operations: no names, no
//! allocation, no recursion, no panics. The same program data are `static` arrays on a flight
//! computer (generated from the file) and owned by the host after loading.
//!
//! Register layout, fixed by whoever builds the program: first the `inputs` registers (written
//! by the caller before [`Program::run`]); the constants are copied from [`Program::constants`]
//! to registers `first_constant ..` at the start of each run (machine code made with
//! [`Native::for_outputs`] holds them itself); every other register holds a computed variable
//! or temporary (zero before the first operation).

mod inputs;
mod table;

pub use inputs::{write_conditions, ModelInput, CONDITION_INPUTS, MODEL_INPUTS, NONE};
pub use table::{BreakpointSet, Extrapolate, TableDef, MAX_DIMS};

use crate::Scalar;

/// The largest register-file size class ([`Program::with_registers`]).
pub const MAX_REGISTER_CLASS: usize = 4096;

/// The register-file size class a program of `registers` registers runs in: the smallest
/// power of two ≥ 64 that holds them (0 beyond [`MAX_REGISTER_CLASS`]).
pub const fn register_class(registers: usize) -> usize {
    let mut c = 64;
    while c < registers {
        c *= 2;
    }
    if c > MAX_REGISTER_CLASS {
        0
    } else {
        c
    }
}

/// One operation: `dst ← f(a, b, …)`, all operands register indices.
///
/// Comparisons and logical operations give 1 for true and 0 for false; a non-zero value is true.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// dst ← a.
    Copy(u16, u16),
    /// dst ← −a.
    Neg(u16, u16),
    /// dst ← |a|.
    Abs(u16, u16),
    /// dst ← √a.
    Sqrt(u16, u16),
    /// dst ← sin a (a in rad).
    Sin(u16, u16),
    /// dst ← cos a.
    Cos(u16, u16),
    /// dst ← tan a.
    Tan(u16, u16),
    /// dst ← asin a (rad).
    Asin(u16, u16),
    /// dst ← acos a (rad).
    Acos(u16, u16),
    /// dst ← atan a (rad).
    Atan(u16, u16),
    /// dst ← eᵃ.
    Exp(u16, u16),
    /// dst ← ln a.
    Ln(u16, u16),
    /// dst ← log₁₀ a.
    Log10(u16, u16),
    /// dst ← ⌊a⌋.
    Floor(u16, u16),
    /// dst ← ⌈a⌉.
    Ceil(u16, u16),
    /// dst ← 1 if a is zero, else 0.
    Not(u16, u16),
    /// dst ← a + b.
    Add(u16, u16, u16),
    /// dst ← a − b.
    Sub(u16, u16, u16),
    /// dst ← a · b.
    Mul(u16, u16, u16),
    /// dst ← a / b.
    Div(u16, u16, u16),
    /// dst ← aᵇ (integer b computed by repeated multiplication when |b| ≤ 8).
    Pow(u16, u16, u16),
    /// dst ← atan2(a, b) (rad).
    Atan2(u16, u16, u16),
    /// dst ← min(a, b).
    Min(u16, u16, u16),
    /// dst ← max(a, b).
    Max(u16, u16, u16),
    /// dst ← a − b ⌊a/b⌋ (the remainder with the sign of b).
    Rem(u16, u16, u16),
    /// dst ← (a < b).
    Lt(u16, u16, u16),
    /// dst ← (a ≤ b).
    Le(u16, u16, u16),
    /// dst ← (a > b).
    Gt(u16, u16, u16),
    /// dst ← (a ≥ b).
    Ge(u16, u16, u16),
    /// dst ← (a = b).
    Eq(u16, u16, u16),
    /// dst ← (a ≠ b).
    Ne(u16, u16, u16),
    /// dst ← a ∧ b.
    And(u16, u16, u16),
    /// dst ← a ∨ b.
    Or(u16, u16, u16),
    /// dst ← a · b + c.
    MulAdd(u16, u16, u16, u16),
    /// dst ← a if cond ≠ 0, else b: `Select(dst, cond, a, b)`.
    Select(u16, u16, u16, u16),
    /// Locates register `input` in breakpoint set `set`: dst ← interval index i, dst+1 ←
    /// fraction t within it (see [`BreakpointSet`]). `Locate(dst, input, set)`.
    Locate(u16, u16, u16),
    /// dst ← the interpolated value of table `table` ([`TableDef`]). `Table(dst, table)`.
    Table(u16, u16),
    /// dst ← Σₖ aₖ·bₖ over the `count` operand pairs from `first` of [`Program::pairs`],
    /// accumulated in order from the first product (a polynomial's column in one operation).
    /// `Dot(dst, first, count)`.
    Dot(u16, u16, u16),
    /// dst ← c₀ + Σₖ aₖ·cₖ: a sum of registers times constants, the form of a polynomial's
    /// column, over the `count` (register aₖ, constant cₖ) terms from `first` of
    /// [`Program::terms`], accumulated in order from the first. With `bias` ≠ 0 the first
    /// term is the constant c₀ alone (its register is not read). The same bits as [`Op::Dot`]
    /// over the same products, without the constants in registers.
    /// `DotK(dst, first, count, bias)`.
    DotK(u16, u16, u16, u16),
}

/// Why a program was refused by [`Program::validate`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProgramError {
    /// Operation `op` names a register at or beyond [`Program::registers`].
    Register {
        /// Index of the operation.
        op: usize,
    },
    /// Operation `op` writes an input or constant register.
    WritesFixed {
        /// Index of the operation.
        op: usize,
    },
    /// Operation `op` names a table or breakpoint set that does not exist.
    Missing {
        /// Index of the operation.
        op: usize,
    },
    /// Table or breakpoint set `index` lies (partly) outside the number store, has no points,
    /// or has more than [`MAX_DIMS`] dimensions.
    Data {
        /// Index of the table (or breakpoint set).
        index: usize,
    },
    /// Breakpoint set `index` is not strictly increasing or holds a non-finite value.
    Breakpoints {
        /// Index of the breakpoint set.
        index: usize,
    },
    /// The constants do not fit their registers, or the program needs more than `R` registers.
    Size,
}

/// A compiled calculation: operations, constants, tables and breakpoint sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Program<'a, S> {
    /// The operations, in evaluation order.
    pub ops: &'a [Op],
    /// Number of input registers (0 .. inputs).
    pub inputs: u16,
    /// Constant values, copied to registers `first_constant ..` at the start of each run
    /// (except for machine code that holds them: [`Native::for_outputs`]).
    pub constants: &'a [S],
    /// First constant register.
    pub first_constant: u16,
    /// Total registers used (inputs, constants, variables and temporaries).
    pub registers: u16,
    /// Breakpoints and table values, flat.
    pub numbers: &'a [S],
    /// Breakpoint sets (offsets into `numbers`).
    pub breakpoints: &'a [BreakpointSet],
    /// Gridded tables (offsets into `numbers`).
    pub tables: &'a [TableDef],
    /// Register pairs of the [`Op::Dot`] operations.
    pub pairs: &'a [(u16, u16)],
    /// (register, constant) terms of the [`Op::DotK`] operations.
    pub terms: &'a [(u16, S)],
    /// Bit k set: the program reads input register k (k < 32), so the caller must compute it;
    /// the inputs it does not read may be left unset.
    pub uses: u32,
    /// Machine code for these operations, if a host made it ([`Native`]); `None` interprets
    /// them (always so on a flight computer).
    pub native: Option<Native<S>>,
}

/// Machine code made from a program's operations by a host (a just-in-time compiler), run by
/// [`Program::with_registers`] in place of the interpreter.
///
/// It is made only through the `unsafe` [`Native::new`] or [`Native::for_outputs`], whose
/// caller vouches for the code, and it remembers the program it was made for (its register
/// count and the addresses of its operations, terms, numbers and constants): a program whose
/// copy was changed afterwards — another register count, other operations or data — is
/// interpreted, never run by stale code.
#[derive(Clone, Copy, Debug)]
pub struct Native<S> {
    entry: unsafe extern "C" fn(*mut S, usize) -> u32,
    context: usize,
    made_for: [usize; 5],
    /// Made by [`Native::for_outputs`]: the code holds the constants itself and leaves only
    /// the registers its caller reads.
    outputs_only: bool,
}

/// Two are equal when made from the same compilation (the same data) for the same program.
impl<S> PartialEq for Native<S> {
    fn eq(&self, other: &Self) -> bool {
        self.context == other.context && self.made_for == other.made_for
    }
}

impl<S> Native<S> {
    /// Machine code `entry` with its data `context`, made for `program`.
    ///
    /// # Safety
    ///
    /// `entry(registers, context)` must be safe to call with `registers` pointing at a register
    /// file of at least `program.registers` values holding the inputs and constants, and must
    /// compute every register exactly as the interpreter does (the same operations in the same
    /// order, bit for bit), returning 1 when a table was looked up outside its breakpoints,
    /// else 0; `context` must stay valid as long as the code can be called. The program must
    /// have passed [`Program::validate`], so that no register outside its file is named.
    pub unsafe fn new(
        entry: unsafe extern "C" fn(*mut S, usize) -> u32,
        context: usize,
        program: &Program<'_, S>,
    ) -> Self {
        Native {
            entry,
            context,
            made_for: Self::fingerprint(program),
            outputs_only: false,
        }
    }

    /// Machine code `entry` with its data `context`, made for `program` and for callers that
    /// read only some of its registers (those the code was told of, which its caller must
    /// read alone): [`Program::with_registers`] then neither copies the constants into the
    /// register file nor expects any other register to be left in it, and [`Program::run`],
    /// which leaves every register, interprets.
    ///
    /// # Safety
    ///
    /// As for [`Native::new`], except that the register file holds what the caller's `load`
    /// wrote (the inputs, and possibly more) and zero elsewhere, the constants not copied; and
    /// that the code must leave in it, exactly as the interpreter computes them, the registers
    /// its caller reads — those it was made for: a caller that later reads others (a copy whose
    /// output registers were changed) reads what the code left, not undefined behaviour but
    /// not the program's values either.
    pub unsafe fn for_outputs(
        entry: unsafe extern "C" fn(*mut S, usize) -> u32,
        context: usize,
        program: &Program<'_, S>,
    ) -> Self {
        Native {
            outputs_only: true,
            // SAFETY: the caller's promise covers `new`'s.
            ..unsafe { Self::new(entry, context, program) }
        }
    }

    /// True when the code was made by [`Native::for_outputs`].
    pub fn outputs_only(&self) -> bool {
        self.outputs_only
    }

    fn fingerprint(p: &Program<'_, S>) -> [usize; 5] {
        [
            p.registers as usize | (p.first_constant as usize) << 16,
            p.ops.as_ptr() as usize ^ p.ops.len().rotate_left(48),
            p.terms.as_ptr() as usize ^ p.terms.len().rotate_left(48),
            p.numbers.as_ptr() as usize ^ p.numbers.len().rotate_left(48),
            p.constants.as_ptr() as usize ^ p.constants.len().rotate_left(48),
        ]
    }

    /// True when this code was made for `program` as it is now.
    pub fn is_for(&self, program: &Program<'_, S>) -> bool {
        // Word by word, the new fingerprint in registers: compared as arrays, it was stored to
        // the stack and loaded back 16 bytes at a time, which no store forwards (a stall on
        // every run, measured as the hottest instruction of `with_registers`).
        let (m, f) = (&self.made_for, Self::fingerprint(program));
        (m[0] ^ f[0]) | (m[1] ^ f[1]) | (m[2] ^ f[2]) | (m[3] ^ f[3]) | (m[4] ^ f[4]) == 0
    }
}

/// Runs `$p` with the first of the register classes `$c` (each at most `$r`) that holds its `$n`
/// registers, returning `$read`'s result from the enclosing function.
macro_rules! register_classes {
    ($p:ident, $n:ident, $r:ident, $load:ident, $read:ident, $($c:literal),*) => {
        $(
            if $n <= $c && $c <= $r {
                let mut regs = [S::ZERO; $c];
                $load(&mut regs);
                let outside = $p.run_in(&mut regs);
                return $read(&regs, outside);
            }
        )*
    };
}

impl<S: Scalar> Program<'_, S> {
    /// An empty program over `inputs` input registers.
    pub const fn empty(inputs: u16) -> Self {
        Self {
            ops: &[],
            inputs,
            constants: &[],
            first_constant: inputs,
            registers: inputs,
            numbers: &[],
            breakpoints: &[],
            tables: &[],
            pairs: &[],
            terms: &[],
            uses: 0,
            native: None,
        }
    }

    /// Checks that every index is in range and every breakpoint set increases, so that
    /// [`Program::run`] computes what the data say (it never panics either way, but an
    /// invalid program reads zeros where its data are missing). `R` is the register capacity
    /// the program will run with.
    pub fn validate<const R: usize>(&self) -> Result<(), ProgramError> {
        let regs = self.registers as usize;
        let (c0, c1) = (
            self.first_constant as usize,
            self.first_constant as usize + self.constants.len(),
        );
        let class = register_class(regs);
        if c1 > regs || class == 0 || class > R || (self.inputs as usize) > c0.max(regs) {
            return Err(ProgramError::Size);
        }
        let fixed = |r: usize| r < self.inputs as usize || (c0..c1).contains(&r);
        for (i, b) in self.breakpoints.iter().enumerate() {
            let pts = self
                .numbers
                .get(b.offset as usize..b.offset as usize + b.len as usize)
                .filter(|p| !p.is_empty())
                .ok_or(ProgramError::Data { index: i })?;
            if pts.iter().any(|x| !x.is_finite()) || pts.windows(2).any(|w| !(w[1] > w[0])) {
                return Err(ProgramError::Breakpoints { index: i });
            }
        }
        for (i, t) in self.tables.iter().enumerate() {
            let d = t.dims as usize;
            if d == 0 || d > MAX_DIMS {
                return Err(ProgramError::Data { index: i });
            }
            let mut size = 1usize;
            for k in 0..d {
                if t.lengths[k] == 0 || t.located[k] as usize + 1 >= regs {
                    return Err(ProgramError::Data { index: i });
                }
                size = size.saturating_mul(t.lengths[k] as usize);
            }
            if (t.values as usize).saturating_add(size) > self.numbers.len() {
                return Err(ProgramError::Data { index: i });
            }
        }
        for (i, op) in self.ops.iter().enumerate() {
            let (dst, srcs, extra) = op.operands();
            let dst_end = if matches!(op, Op::Locate(..)) {
                dst as usize + 1
            } else {
                dst as usize
            };
            if dst_end >= regs || srcs.iter().any(|&s| s as usize >= regs) {
                return Err(ProgramError::Register { op: i });
            }
            if fixed(dst as usize) || (matches!(op, Op::Locate(..)) && fixed(dst as usize + 1)) {
                return Err(ProgramError::WritesFixed { op: i });
            }
            match (op, extra) {
                (Op::Locate(..), Some(set)) if set as usize >= self.breakpoints.len() => {
                    return Err(ProgramError::Missing { op: i })
                }
                (Op::Table(..), Some(tab)) if tab as usize >= self.tables.len() => {
                    return Err(ProgramError::Missing { op: i })
                }
                _ => {}
            }
            if let Op::Dot(_, first, count) = *op {
                let pairs = self
                    .pairs
                    .get(first as usize..first as usize + count as usize)
                    .ok_or(ProgramError::Missing { op: i })?;
                if pairs.iter().any(|&(a, b)| a as usize >= regs || b as usize >= regs) {
                    return Err(ProgramError::Register { op: i });
                }
            }
            if let Op::DotK(_, first, count, _) = *op {
                let terms = self
                    .terms
                    .get(first as usize..first as usize + count as usize)
                    .ok_or(ProgramError::Missing { op: i })?;
                if terms.iter().any(|&(a, _)| a as usize >= regs) {
                    return Err(ProgramError::Register { op: i });
                }
            }
        }
        Ok(())
    }

    /// True when the program reads input register `k`.
    #[inline(always)]
    pub fn reads(&self, k: usize) -> bool {
        k >= 32 || self.uses >> k & 1 == 1
    }

    /// The value of register `reg` after a run (0 for [`NONE`] or out of range).
    #[inline(always)]
    pub fn read(regs: &[S], reg: u16) -> S {
        regs.get(reg as usize).copied().unwrap_or(S::ZERO)
    }

    /// Runs the program over `regs` (at least [`Program::registers`] long), whose input
    /// registers the caller has written, leaving every register's value in it. Returns true
    /// when a table was looked up outside its breakpoints (extrapolated or held, as the table
    /// says).
    pub fn run(&self, regs: &mut [S]) -> bool {
        // Code that leaves only its caller's registers does not serve here: interpreted.
        let program = match self.native {
            Some(n) if n.outputs_only => Program { native: None, ..*self },
            _ => *self,
        };
        // Both closures reach `regs` through a `Cell` (taken and put back): no borrow flag, so no
        // `RefCell` panic path.
        let regs = core::cell::Cell::new(Some(regs));
        program.with_registers::<{ MAX_REGISTER_CLASS }, bool>(
            |r| {
                let caller = regs.take();
                if let Some(c) = &caller {
                    for (d, s) in r.iter_mut().zip(c.iter()) {
                        *d = *s;
                    }
                }
                regs.set(caller);
            },
            |r, outside| {
                if let Some(c) = regs.take() {
                    for (d, s) in c.iter_mut().zip(r) {
                        *d = *s;
                    }
                }
                outside
            },
        )
    }

    /// Runs the program with a register file of at most `R` registers on the stack: `load`
    /// writes the inputs, `read` takes the results and whether a table was looked up outside
    /// its breakpoints. Machine code made with [`Native::for_outputs`] leaves only the
    /// registers it was made for; the interpreter and [`Native::new`]'s code leave every one.
    ///
    /// The register file is the smallest power-of-two size class ([`register_class`]: 64 …
    /// 4096, at most `R`) that holds [`Program::registers`]; every register index is masked to
    /// it, so no access can fall outside it (a program that [`Program::validate`] accepts never
    /// needs the mask) and no access needs a bounds check. Give `R` ≥
    /// `register_class(registers)`. A program larger than `R` computes nothing (all zeros, and
    /// `outside` true).
    ///
    /// The classes of 64 and 128 registers (at most 1 KB in f64) are run here, in the caller's
    /// frame; the larger ones in a function of their own, so that a caller's frame never
    /// holds the 32 KB of the largest class and need not probe its stack pages on every run.
    #[inline]
    pub fn with_registers<const R: usize, T>(
        &self,
        load: impl FnOnce(&mut [S]),
        read: impl FnOnce(&[S], bool) -> T,
    ) -> T {
        let n = self.registers as usize;
        register_classes!(self, n, R, load, read, 64, 128);
        self.with_large_registers::<R, T>(load, read)
    }

    /// [`Program::with_registers`] for the classes of 256 registers and more.
    #[inline(never)]
    fn with_large_registers<const R: usize, T>(
        &self,
        load: impl FnOnce(&mut [S]),
        read: impl FnOnce(&[S], bool) -> T,
    ) -> T {
        let n = self.registers as usize;
        register_classes!(self, n, R, load, read, 256, 512, 1024, 2048, 4096);
        // Too large for `R`: nothing is computed.
        let _ = load;
        read(&[S::ZERO; 64], true)
    }

    #[inline(always)]
    fn run_in<const C: usize>(&self, regs: &mut [S; C]) -> bool {
        let native = self.native.filter(|n| n.is_for(self) && (self.registers as usize) <= C);
        let first = self.first_constant as usize;
        if !native.is_some_and(|n| n.outputs_only) {
            if let Some(dst) = regs.get_mut(first..first + self.constants.len()) {
                // One copy of the contiguous constant block (the lengths are equal by
                // construction).
                dst.copy_from_slice(self.constants);
            }
        }
        if let Some(n) = native {
            // SAFETY: `Native::new`'s (or `for_outputs`') caller vouched that the code is safe
            // to call with a register file of the program's size, which `regs` (C ≥ registers)
            // is, holding the inputs and (unless the code holds them) the constants; the
            // fingerprint says the program is the one the code was made for.
            return unsafe { (n.entry)(regs.as_mut_ptr(), n.context) } != 0;
        }
        let mut outside = false;
        for op in self.ops {
            self.step(op, regs, &mut outside);
        }
        outside
    }

    #[inline(always)]
    fn step<const C: usize>(&self, op: &Op, r: &mut [S; C], outside: &mut bool) {
        let g = |r: &[S; C], i: u16| r[i as usize & (C - 1)];
        let b2 = |x: bool| if x { S::ONE } else { S::ZERO };
        let (dst, v) = match *op {
            Op::Copy(d, a) => (d, g(r, a)),
            Op::Neg(d, a) => (d, -g(r, a)),
            Op::Abs(d, a) => (d, g(r, a).abs()),
            Op::Sqrt(d, a) => (d, g(r, a).sqrt()),
            Op::Sin(d, a) => (d, g(r, a).sin()),
            Op::Cos(d, a) => (d, g(r, a).cos()),
            Op::Tan(d, a) => (d, g(r, a).tan()),
            Op::Asin(d, a) => (d, g(r, a).asin()),
            Op::Acos(d, a) => (d, g(r, a).acos()),
            Op::Atan(d, a) => (d, g(r, a).atan()),
            Op::Exp(d, a) => (d, g(r, a).exp()),
            Op::Ln(d, a) => (d, g(r, a).ln()),
            Op::Log10(d, a) => (d, g(r, a).log10()),
            Op::Floor(d, a) => (d, g(r, a).floor()),
            Op::Ceil(d, a) => (d, -(-g(r, a)).floor()),
            Op::Not(d, a) => (d, b2(g(r, a) == S::ZERO)),
            Op::Add(d, a, b) => (d, g(r, a) + g(r, b)),
            Op::Sub(d, a, b) => (d, g(r, a) - g(r, b)),
            Op::Mul(d, a, b) => (d, g(r, a) * g(r, b)),
            Op::Div(d, a, b) => (d, g(r, a) / g(r, b)),
            Op::Pow(d, a, b) => (d, pow(g(r, a), g(r, b))),
            Op::Atan2(d, a, b) => (d, g(r, a).atan2(g(r, b))),
            Op::Min(d, a, b) => (d, g(r, a).min(g(r, b))),
            Op::Max(d, a, b) => (d, g(r, a).max(g(r, b))),
            Op::Rem(d, a, b) => {
                let (x, y) = (g(r, a), g(r, b));
                (d, x - y * (x / y).floor())
            }
            Op::Lt(d, a, b) => (d, b2(g(r, a) < g(r, b))),
            Op::Le(d, a, b) => (d, b2(g(r, a) <= g(r, b))),
            Op::Gt(d, a, b) => (d, b2(g(r, a) > g(r, b))),
            Op::Ge(d, a, b) => (d, b2(g(r, a) >= g(r, b))),
            Op::Eq(d, a, b) => (d, b2(g(r, a) == g(r, b))),
            Op::Ne(d, a, b) => (d, b2(g(r, a) != g(r, b))),
            Op::And(d, a, b) => (d, b2(g(r, a) != S::ZERO && g(r, b) != S::ZERO)),
            Op::Or(d, a, b) => (d, b2(g(r, a) != S::ZERO || g(r, b) != S::ZERO)),
            Op::MulAdd(d, a, b, c) => (d, g(r, a) * g(r, b) + g(r, c)),
            Op::Select(d, c, a, b) => (d, if g(r, c) != S::ZERO { g(r, a) } else { g(r, b) }),
            Op::Locate(d, a, set) => {
                let x = g(r, a);
                let (i, t, out) = match (self.breakpoints.get(set as usize), self.numbers) {
                    (Some(bp), nums) => bp.locate(nums, x),
                    (None, _) => (0, S::ZERO, true),
                };
                *outside |= out;
                r[(d as usize + 1) & (C - 1)] = t;
                (d, S::c(i as f64))
            }
            Op::Table(d, t) => {
                let v = match self.tables.get(t as usize) {
                    Some(tab) => tab.interpolate(self.numbers, &r[..]),
                    None => S::ZERO,
                };
                (d, v)
            }
            Op::Dot(d, first, count) => {
                let pairs = self
                    .pairs
                    .get(first as usize..first as usize + count as usize)
                    .unwrap_or(&[]);
                let mut acc = S::ZERO;
                if let Some((&(a, b), rest)) = pairs.split_first() {
                    acc = g(r, a) * g(r, b);
                    for &(a, b) in rest {
                        acc = g(r, a) * g(r, b) + acc;
                    }
                }
                (d, acc)
            }
            Op::DotK(d, first, count, bias) => {
                let terms = self
                    .terms
                    .get(first as usize..first as usize + count as usize)
                    .unwrap_or(&[]);
                let mut acc = S::ZERO;
                if let Some((&(a, c), rest)) = terms.split_first() {
                    acc = if bias != 0 { c } else { g(r, a) * c };
                    for &(a, c) in rest {
                        acc = g(r, a) * c + acc;
                    }
                }
                (d, acc)
            }
        };
        r[dst as usize & (C - 1)] = v;
    }
}

impl Op {
    /// The destination register, the source registers (up to three) and the table or
    /// breakpoint-set index the operation names.
    pub fn operands(&self) -> (u16, Srcs, Option<u16>) {
        match *self {
            Op::Copy(d, a)
            | Op::Neg(d, a)
            | Op::Abs(d, a)
            | Op::Sqrt(d, a)
            | Op::Sin(d, a)
            | Op::Cos(d, a)
            | Op::Tan(d, a)
            | Op::Asin(d, a)
            | Op::Acos(d, a)
            | Op::Atan(d, a)
            | Op::Exp(d, a)
            | Op::Ln(d, a)
            | Op::Log10(d, a)
            | Op::Floor(d, a)
            | Op::Ceil(d, a)
            | Op::Not(d, a) => (d, Srcs::one(a), None),
            Op::Add(d, a, b)
            | Op::Sub(d, a, b)
            | Op::Mul(d, a, b)
            | Op::Div(d, a, b)
            | Op::Pow(d, a, b)
            | Op::Atan2(d, a, b)
            | Op::Min(d, a, b)
            | Op::Max(d, a, b)
            | Op::Rem(d, a, b)
            | Op::Lt(d, a, b)
            | Op::Le(d, a, b)
            | Op::Gt(d, a, b)
            | Op::Ge(d, a, b)
            | Op::Eq(d, a, b)
            | Op::Ne(d, a, b)
            | Op::And(d, a, b)
            | Op::Or(d, a, b) => (d, Srcs::two(a, b), None),
            Op::MulAdd(d, a, b, c) | Op::Select(d, a, b, c) => (d, Srcs::three(a, b, c), None),
            Op::Locate(d, a, set) => (d, Srcs::one(a), Some(set)),
            Op::Table(d, t) => (d, Srcs::none(), Some(t)),
            Op::Dot(d, _, _) | Op::DotK(d, _, _, _) => (d, Srcs::none(), None),
        }
    }
}

/// The source operands of an [`Op`], without allocation.
/// Up to three source registers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Srcs {
    regs: [u16; 3],
    len: u8,
}
impl Srcs {
    /// None.
    pub const fn none() -> Self {
        Self { regs: [0; 3], len: 0 }
    }
    /// One.
    pub const fn one(a: u16) -> Self {
        Self {
            regs: [a, 0, 0],
            len: 1,
        }
    }
    /// Two.
    pub const fn two(a: u16, b: u16) -> Self {
        Self {
            regs: [a, b, 0],
            len: 2,
        }
    }
    /// Three.
    pub const fn three(a: u16, b: u16, c: u16) -> Self {
        Self {
            regs: [a, b, c],
            len: 3,
        }
    }
    /// The registers.
    pub fn iter(&self) -> impl Iterator<Item = &u16> {
        self.regs.iter().take(self.len as usize)
    }
}

/// aᵇ: repeated multiplication for small integer exponents (exact, and what hand-written
/// polynomials compute), libm's `pow` otherwise ([`Op::Pow`]).
#[inline]
pub fn pow<S: Scalar>(a: S, b: S) -> S {
    let bf = b.to_f64();
    if bf == libm::floor(bf) && libm::fabs(bf) <= 8.0 {
        let n = libm::fabs(bf) as u32;
        let mut p = S::ONE;
        for _ in 0..n {
            p *= a;
        }
        if bf < 0.0 {
            S::ONE / p
        } else {
            p
        }
    } else {
        a.powf(b)
    }
}
