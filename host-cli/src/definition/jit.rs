//! Machine code for the core's programs: the host compiles each program of a loaded aircraft
//! once, at load, with Cranelift (a code generator written in Rust, the one of Wasmtime), into a
//! function the core runs in place of its interpreter ([`dasmat_core::calc::Native`]).
//!
//! The function does what the interpreter does, operation by operation and bit for bit: each
//! operation writes its result to the register file ([`compile`]) or, for a caller that reads
//! only some registers ([`compile_for_outputs`]), keeps it and stores only those at the end; it
//! reads its operands from the file or, where the code has them already (computed, loaded
//! before, or a constant, which is an immediate), uses those values (Cranelift keeps them in
//! machine registers where it can), arithmetic is the same IEEE operations in
//! the same order (a·b + c stays a multiplication and an addition, never a fused one), and
//! everything that is not plain arithmetic — the transcendental functions, `pow`, and the
//! interpolation of tables of three or more dimensions — calls the very functions the
//! interpreter calls; breakpoints are located (sets of up to 64 points, the breakpoints
//! constants of the code) and 1- and 2-dimensional tables interpolated in line, with the
//! interpreter's arithmetic and its reading of indexes. What it
//! saves is the interpreter's dispatch: a jump table, masked operand fetches and a store per
//! operation, and the loop over a `DotK`'s (register, constant) pairs, whose constants become
//! immediates.
//!
//! No program is compiled before [`Program::validate`] accepts it, so the code never names a
//! register outside the file. `DASMAT_JIT=0` keeps the interpreter (for comparison).

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::types::{F64, I32, I64};
use cranelift_codegen::ir::{AbiParam, FuncRef, InstBuilder, MemFlagsData, Signature, Value};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{default_libcall_names, Linkage, Module};
use dasmat_core::calc::{BreakpointSet, Extrapolate, Native, Op, Program, TableDef, MAX_REGISTER_CLASS};
use dasmat_core::Scalar;

/// True unless `DASMAT_JIT=0`.
pub fn enabled() -> bool {
    std::env::var("DASMAT_JIT").map_or(true, |v| v != "0")
}

/// The three programs of a loaded aircraft (aerodynamics, propulsion, mass), each with the registers the core reads from it
/// after a run (for [`compile_for_outputs`]).
pub fn programs_with_outputs<const K: usize, const N: usize>(
    a: &mut crate::definition::data_aircraft::DataAircraft<K, N>,
) -> [(&mut Program<'static, f64>, Vec<u16>); 3] {
    let (mut aero, mut propulsion, mut mass) = (Vec::new(), Vec::new(), Vec::new());
    a.aerodynamics.registers_read(|r| aero.push(r));
    a.propulsion.registers_read(|r| propulsion.push(r));
    a.mass.registers_read(|r| mass.push(r));
    [
        (&mut a.aerodynamics.program, aero),
        (&mut a.propulsion.program, propulsion),
        (&mut a.mass.program, mass),
    ]
}

/// The aircraft `a` with its programs interpreted (as `DASMAT_JIT=0` and the flight computer
/// run them): for comparisons.
pub fn interpreted<const K: usize, const N: usize>(
    a: &crate::definition::data_aircraft::DataAircraft<K, N>,
) -> crate::definition::data_aircraft::DataAircraft<K, N> {
    let mut b = *a;
    for (p, _) in programs_with_outputs(&mut b) {
        p.native = None;
    }
    b
}

/// What the helpers of one compiled program read: the program's data.
struct Context {
    program: Program<'static, f64>,
}

fn context<'a>(ctx: usize) -> &'a Context {
    // SAFETY: `ctx` is the address of a leaked `Context` (see `compile`), alive for the process.
    unsafe { &*(ctx as *const Context) }
}

fn registers<'a>(c: &Context, regs: *mut f64) -> &'a mut [f64] {
    // SAFETY: the core calls the code with the program's register file, at least
    // `program.registers` long (`Program::with_registers`), and nothing else holds it meanwhile.
    unsafe { std::slice::from_raw_parts_mut(regs, c.program.registers as usize) }
}

/// `Op::Locate`: register `dst` ← interval index, `dst + 1` ← fraction; 1 when outside.
extern "C" fn locate(ctx: usize, regs: *mut f64, dst: u32, input: u32, set: u32) -> u32 {
    let c = context(ctx);
    let r = registers(c, regs);
    let x = r.get(input as usize).copied().unwrap_or(0.0);
    let (i, t, out) = match c.program.breakpoints.get(set as usize) {
        Some(bp) => bp.locate(c.program.numbers, x),
        None => (0, 0.0, true),
    };
    if let Some(v) = r.get_mut(dst as usize + 1) {
        *v = t;
    }
    if let Some(v) = r.get_mut(dst as usize) {
        *v = i as f64;
    }
    out as u32
}

/// `Op::Table`: register `dst` ← the interpolated value of table `table`.
extern "C" fn table(ctx: usize, regs: *mut f64, dst: u32, table: u32) {
    let c = context(ctx);
    let r = registers(c, regs);
    let v = match c.program.tables.get(table as usize) {
        Some(t) => t.interpolate(c.program.numbers, r),
        None => 0.0,
    };
    if let Some(d) = r.get_mut(dst as usize) {
        *d = v;
    }
}

// The core's functions (libm's), not std's: `<f64 as Scalar>::…`.
macro_rules! unary {
    ($($name:ident),* $(,)?) => {
        $(extern "C" fn $name(x: f64) -> f64 { <f64 as Scalar>::$name(x) })*
    };
}
unary!(sin, cos, tan, asin, acos, atan, exp, ln, log10, floor);
extern "C" fn pow(a: f64, b: f64) -> f64 {
    dasmat_core::calc::pow(a, b)
}
extern "C" fn atan2(a: f64, b: f64) -> f64 {
    <f64 as Scalar>::atan2(a, b)
}

/// The helpers by name, with their addresses.
fn helpers() -> Vec<(&'static str, *const u8)> {
    vec![
        ("dasmat_sin", sin as *const u8),
        ("dasmat_cos", cos as *const u8),
        ("dasmat_tan", tan as *const u8),
        ("dasmat_asin", asin as *const u8),
        ("dasmat_acos", acos as *const u8),
        ("dasmat_atan", atan as *const u8),
        ("dasmat_exp", exp as *const u8),
        ("dasmat_ln", ln as *const u8),
        ("dasmat_log10", log10 as *const u8),
        ("dasmat_floor", floor as *const u8),
        ("dasmat_pow", pow as *const u8),
        ("dasmat_atan2", atan2 as *const u8),
        ("dasmat_locate", locate as *const u8),
        ("dasmat_table", table as *const u8),
    ]
}

/// Compiles `p` to machine code that leaves every register as the interpreter does. Errors (a
/// program the core refuses, a machine Cranelift does not support) leave the caller with the
/// interpreter.
pub fn compile(p: &Program<'static, f64>) -> Result<Native<f64>, String> {
    compile_with(p, None)
}

/// Compiles `p` for a caller that reads only the registers `outputs` after a run
/// ([`Native::for_outputs`]): the constants are immediates of the code, not copied into the
/// register file, and no other result is stored. A program that calls a helper reading the
/// register file (a breakpoint set of more than 64 points, a table of three or more
/// dimensions) is compiled as [`compile`] does.
pub fn compile_for_outputs(p: &Program<'static, f64>, outputs: &[u16]) -> Result<Native<f64>, String> {
    compile_with(p, Some(outputs))
}

/// True when an operation of `p` is a helper call that reads its operands from the register
/// file (not compiled in line).
fn reads_register_file(p: &Program<'static, f64>) -> bool {
    p.ops.iter().any(|op| match *op {
        Op::Locate(_, _, set) => inline_set(p, set).is_none(),
        Op::Table(_, t) => inline_table(p, t).is_none(),
        _ => false,
    })
}

/// The breakpoints of set `set` when its location is compiled in line: 2 to
/// [`INLINE_BREAKPOINTS`] points in the number store (others call the helper).
fn inline_set(p: &Program<'static, f64>, set: u16) -> Option<(&'static BreakpointSet, &'static [f64])> {
    let s = p.breakpoints.get(set as usize)?;
    let start = s.offset as usize;
    let bp = p.numbers.get(start..start + s.len as usize)?;
    (2..=INLINE_BREAKPOINTS).contains(&bp.len()).then_some((s, bp))
}

/// Table `t` when its interpolation is compiled in line: 1 or 2 dimensions (others call the
/// helper).
fn inline_table(p: &Program<'static, f64>, t: u16) -> Option<&'static TableDef> {
    p.tables.get(t as usize).filter(|def| def.dims <= 2)
}

fn compile_with(p: &Program<'static, f64>, outputs: Option<&[u16]>) -> Result<Native<f64>, String> {
    let outputs = outputs.filter(|_| !reads_register_file(p));
    p.validate::<MAX_REGISTER_CLASS>()
        .map_err(|e| format!("program refused: {e:?}"))?;
    let mut flags = settings::builder();
    let set = |f: &mut settings::Builder, k: &str, v: &str| f.set(k, v).map_err(|e| format!("cranelift flag {k}: {e}"));
    set(&mut flags, "opt_level", "speed")?;
    set(&mut flags, "use_colocated_libcalls", "false")?;
    set(&mut flags, "is_pic", "false")?;
    let isa = cranelift_native::builder()
        .map_err(|m| format!("this machine is not supported by the code generator: {m}"))?
        .finish(settings::Flags::new(flags))
        .map_err(|e| format!("code generator: {e}"))?;
    let mut jb = JITBuilder::with_isa(isa, default_libcall_names());
    for (name, ptr) in helpers() {
        jb.symbol(name, ptr);
    }
    let mut module = JITModule::new(jb);
    let ptr = module.target_config().pointer_type();
    let sig = |params: &[cranelift_codegen::ir::Type], ret: Option<cranelift_codegen::ir::Type>| {
        let mut s: Signature = module.make_signature();
        // 32-bit integers widened as the C convention of every target wants them.
        let param = |t: cranelift_codegen::ir::Type| {
            if t == I32 {
                AbiParam::new(t).uext()
            } else {
                AbiParam::new(t)
            }
        };
        s.params.extend(params.iter().map(|&t| param(t)));
        s.returns.extend(ret.map(param));
        s
    };
    let main_sig = sig(&[ptr, ptr], Some(I32));
    let unary_sig = sig(&[F64], Some(F64));
    let binary_sig = sig(&[F64, F64], Some(F64));
    let locate_sig = sig(&[ptr, ptr, I32, I32, I32], Some(I32));
    let table_sig = sig(&[ptr, ptr, I32, I32], None);
    let err = |e: cranelift_module::ModuleError| format!("code generator: {e}");
    let main = module
        .declare_function("program", Linkage::Local, &main_sig)
        .map_err(err)?;
    let mut imports = std::collections::HashMap::new();
    for (name, _) in helpers() {
        let s = match name {
            "dasmat_pow" | "dasmat_atan2" => &binary_sig,
            "dasmat_locate" => &locate_sig,
            "dasmat_table" => &table_sig,
            _ => &unary_sig,
        };
        imports.insert(name, module.declare_function(name, Linkage::Import, s).map_err(err)?);
    }

    let ctx_data: &'static Context = Box::leak(Box::new(Context { program: *p }));
    let mut ctx = module.make_context();
    ctx.func.signature = main_sig.clone();
    let mut fbc = FunctionBuilderContext::new();
    {
        let mut b = FunctionBuilder::new(&mut ctx.func, &mut fbc);
        let refs: std::collections::HashMap<&str, FuncRef> = imports
            .iter()
            .map(|(n, id)| (*n, module.declare_func_in_func(*id, b.func)))
            .collect();
        let block = b.create_block();
        b.append_block_params_for_function_params(block);
        b.switch_to_block(block);
        b.seal_block(block);
        let regs = b.block_params(block)[0];
        let cx = b.block_params(block)[1];
        let mut g = Gen {
            regs,
            cx,
            ptr,
            refs,
            known: vec![None; p.registers as usize],
            index: vec![None; p.registers as usize],
            constants: (p.first_constant, p.constants),
            store_all: outputs.is_none(),
        };
        let mut outside = b.ins().iconst(I32, 0);
        for op in p.ops {
            if let Some(o) = g.op(&mut b, p, op) {
                outside = b.ins().bor(outside, o);
            }
        }
        // The caller's registers, at the end: each as the code has it (computed, loaded or a
        // constant); a register the code never touched is an input the caller wrote, or one
        // no operation writes (what the caller's load left, as for the interpreter).
        let mut written = std::collections::HashSet::new();
        for &r in outputs.unwrap_or(&[]) {
            if written.insert(r) {
                if let Some(v) = g
                    .known
                    .get(r as usize)
                    .copied()
                    .flatten()
                    .or_else(|| g.constant(&mut b, r))
                {
                    b.ins().store(MemFlagsData::trusted(), v, regs, i32::from(r) * 8);
                }
            }
        }
        b.ins().return_(&[outside]);
        b.finalize(module.target_config());
    }
    module.define_function(main, &mut ctx).map_err(err)?;
    module.clear_context(&mut ctx);
    module.finalize_definitions().map_err(err)?;
    let code = module.get_finalized_function(main);
    // The code lives for the process, as the loaded aircraft's data do.
    std::mem::forget(module);
    // SAFETY: `code` is the function just defined with the signature (pointer, pointer) → i32,
    // the C calling convention of the host (`make_signature`).
    let entry: unsafe extern "C" fn(*mut f64, usize) -> u32 = unsafe { std::mem::transmute(code) };
    let context = ctx_data as *const Context as usize;
    // SAFETY: the code reads and writes only registers below `p.registers` (the program passed
    // `validate` above), computes them as the interpreter does (this module's tests check it
    // bit for bit), and its context (leaked above) lives for the process. Compiled for
    // `outputs`, it reads no constant from the register file (they are immediates), calls no
    // helper that reads the file, and stores each of `outputs` that it computed, loaded or
    // holds as a constant; the others it never touched, so they hold what the caller wrote.
    Ok(unsafe {
        match outputs {
            Some(_) => Native::for_outputs(entry, context, p),
            None => Native::new(entry, context, p),
        }
    })
}

/// The address of the f64 at `index` (an I64) from `base` (a pointer of type `ptr`).
fn element_address(b: &mut FunctionBuilder<'_>, ptr: cranelift_codegen::ir::Type, base: Value, index: Value) -> Value {
    let offset = b.ins().imul_imm_u(index, 8);
    let offset = if ptr == I64 {
        offset
    } else {
        b.ins().ireduce(ptr, offset)
    };
    b.ins().iadd(base, offset)
}

/// The code generator's state for one program.
struct Gen<'a> {
    regs: Value,
    cx: Value,
    /// The machine's pointer type.
    ptr: cranelift_codegen::ir::Type,
    refs: std::collections::HashMap<&'a str, FuncRef>,
    /// The value each register holds now, where the code has it (loaded or computed): a read
    /// of it uses that value instead of loading the register back, so no chain of operations
    /// waits on the memory round trip of a store and a load. With `store_all`, every result is
    /// still stored (the helpers and the caller read the register file); a helper's results
    /// are loaded.
    known: Vec<Option<Value>>,
    /// The interval index (an integer) a `Locate` in line left in a register, for the tables
    /// that read it; cleared when the register is written again.
    index: Vec<Option<Value>>,
    /// The program's first constant register and its constants: a read of one is an immediate.
    constants: (u16, &'static [f64]),
    /// Every result stored in the register file (for the helpers and a caller that reads any
    /// register); otherwise only the caller's registers, at the end.
    store_all: bool,
}

/// The largest breakpoint set whose location is compiled in line (one comparison per point).
const INLINE_BREAKPOINTS: usize = 64;

impl Gen<'_> {
    fn load(&mut self, b: &mut FunctionBuilder<'_>, r: u16) -> Value {
        if let Some(Some(v)) = self.known.get(r as usize) {
            return *v;
        }
        let v = match self.constant(b, r) {
            Some(c) => c,
            None => b.ins().load(F64, MemFlagsData::trusted(), self.regs, i32::from(r) * 8),
        };
        self.remember(r, Some(v));
        v
    }
    /// Register `r`'s constant as an immediate, when `r` is a constant register. The value is
    /// the one the register file would hold: no operation writes a constant register
    /// (`Program::validate`), and the code serves only the program it was made for (its
    /// constants' address is part of the fingerprint).
    fn constant(&self, b: &mut FunctionBuilder<'_>, r: u16) -> Option<Value> {
        let (first, values) = self.constants;
        let c = *values.get(usize::from(r.checked_sub(first)?))?;
        Some(b.ins().f64const(c))
    }
    fn store(&mut self, b: &mut FunctionBuilder<'_>, r: u16, v: Value) {
        if self.store_all {
            b.ins().store(MemFlagsData::trusted(), v, self.regs, i32::from(r) * 8);
        }
        self.remember(r, Some(v));
    }
    fn remember(&mut self, r: u16, v: Option<Value>) {
        if let Some(k) = self.known.get_mut(r as usize) {
            *k = v;
        }
        if let Some(k) = self.index.get_mut(r as usize) {
            *k = None;
        }
    }
    fn call1(&self, b: &mut FunctionBuilder<'_>, f: &str, x: Value) -> Value {
        let call = b.ins().call(self.refs[f], &[x]);
        b.inst_results(call)[0]
    }
    fn call2(&self, b: &mut FunctionBuilder<'_>, f: &str, x: Value, y: Value) -> Value {
        let call = b.ins().call(self.refs[f], &[x, y]);
        b.inst_results(call)[0]
    }
    fn flag(&self, b: &mut FunctionBuilder<'_>, c: Value) -> Value {
        let (one, zero) = (b.ins().f64const(1.0), b.ins().f64const(0.0));
        b.ins().select(c, one, zero)
    }
    /// A value's truth as the interpreter takes it: x ≠ 0 (NaN is true).
    fn truth(&self, b: &mut FunctionBuilder<'_>, x: Value) -> Value {
        let zero = b.ins().f64const(0.0);
        b.ins().fcmp(FloatCC::NotEqual, x, zero)
    }

    /// A breakpoint location in line, as [`dasmat_core::calc::BreakpointSet::locate`] finds it,
    /// for a set of 2 to [`INLINE_BREAKPOINTS`] points in the number store (others call the
    /// helper; `None`). The breakpoints are constants of the code: the interval is the count of
    /// interior breakpoints x₁ … x_{n−2} that x reaches (x ≥ xₖ), which is the largest
    /// i ≤ n − 2 with xᵢ ≤ x on strictly increasing points, 0 below them and for NaN; the
    /// fraction t = (x − xᵢ)/(xᵢ₊₁ − xᵢ) is computed from the store's xᵢ and xᵢ₊₁, then held or
    /// extrapolated beyond the ends as the set's rule says. Returns the "outside" flag.
    fn locate_inline(
        &mut self,
        b: &mut FunctionBuilder<'_>,
        p: &Program<'static, f64>,
        op: (u16, u16, u16),
    ) -> Option<Value> {
        let (d, a, set) = op;
        let (s, bp) = inline_set(p, set)?;
        let n = bp.len();
        let x = self.load(b, a);
        let lo = b.ins().f64const(bp[0]);
        let hi = b.ins().f64const(bp[n - 1]);
        let below = b.ins().fcmp(FloatCC::LessThan, x, lo);
        let above = b.ins().fcmp(FloatCC::GreaterThan, x, hi);
        let mut i = b.ins().iconst(I64, 0);
        for &xk in &bp[1..n - 1] {
            let c = b.ins().f64const(xk);
            let reached = b.ins().fcmp(FloatCC::GreaterThanOrEqual, x, c);
            let reached = b.ins().uextend(I64, reached);
            i = b.ins().iadd(i, reached);
        }
        // xᵢ and xᵢ₊₁ from the store: i ≤ n − 2, so both lie in the set.
        let first = b.ins().iconst(self.ptr, bp.as_ptr() as i64);
        let at = element_address(b, self.ptr, first, i);
        let x0 = b.ins().load(F64, MemFlagsData::trusted(), at, 0);
        let x1 = b.ins().load(F64, MemFlagsData::trusted(), at, 8);
        let num = b.ins().fsub(x, x0);
        let den = b.ins().fsub(x1, x0);
        let t = b.ins().fdiv(num, den);
        let (zero, one) = (b.ins().f64const(0.0), b.ins().f64const(1.0));
        let t = match s.extrapolate {
            Extrapolate::Both => t,
            Extrapolate::Min => b.ins().select(above, one, t),
            Extrapolate::Max => b.ins().select(below, zero, t),
            Extrapolate::Neither => {
                let t = b.ins().select(below, zero, t);
                b.ins().select(above, one, t)
            }
        };
        self.store(b, d.wrapping_add(1), t);
        let index = b.ins().fcvt_from_uint(F64, i);
        self.store(b, d, index);
        if let Some(k) = self.index.get_mut(d as usize) {
            *k = Some(i);
        }
        let outside = b.ins().bor(below, above);
        Some(b.ins().uextend(I32, outside))
    }

    /// A 1- or 2-dimensional table's interpolation in line, as [`TableDef::interpolate`]
    /// computes it: the cell's index from its register as `as usize` converts it (NaN and
    /// negative to 0, saturating), each corner's value read where it lies in the number store
    /// and 0 where it does not (the interpreter's `get(..).unwrap_or(0)`), and the same blend
    /// in the same order. Every load is in bounds: its index is clamped to the store, and an
    /// index clamped is one whose value is replaced by 0. An index is first limited to the
    /// store's length L (any larger one puts every corner outside, in both), so no sum
    /// overflows.
    fn table_inline(&mut self, b: &mut FunctionBuilder<'_>, p: &Program<'static, f64>, def: &TableDef) -> Value {
        let store_len = p.numbers.len() as i64;
        let ptr = self.ptr;
        let numbers = b.ins().iconst(ptr, p.numbers.as_ptr() as i64);
        let len = b.ins().iconst(I64, store_len);
        let cell = |g: &mut Self, b: &mut FunctionBuilder<'_>, k: usize| {
            let at = def.located[k];
            let i = match g.index.get(at as usize) {
                Some(Some(i)) => *i,
                _ => {
                    let i = g.load(b, at);
                    b.ins().fcvt_to_uint_sat(I64, i)
                }
            };
            (b.ins().umin(i, len), g.load(b, at + 1))
        };
        let value = |b: &mut FunctionBuilder<'_>, index: Value| {
            let inside = b
                .ins()
                .icmp(cranelift_codegen::ir::condcodes::IntCC::UnsignedLessThan, index, len);
            let last = b.ins().iconst(I64, (store_len - 1).max(0));
            let safe = b.ins().umin(index, last);
            let at = element_address(b, ptr, numbers, safe);
            let v = b.ins().load(F64, MemFlagsData::trusted(), at, 0);
            let zero = b.ins().f64const(0.0);
            b.ins().select(inside, v, zero)
        };
        let one = b.ins().f64const(1.0);
        let zero = b.ins().f64const(0.0);
        let values = b.ins().iconst(I64, i64::from(def.values));
        if def.dims == 1 {
            let (i, t) = cell(self, b, 0);
            let base = b.ins().iadd(values, i);
            let second = i64::from(def.lengths[0] > 1);
            let next = b.ins().iadd_imm_u(base, second);
            let (v0, v1) = (value(b, base), value(b, next));
            let u = b.ins().fsub(one, t);
            let m0 = b.ins().fmul(u, v0);
            let y = b.ins().fadd(zero, m0);
            let m1 = b.ins().fmul(t, v1);
            return b.ins().fadd(y, m1);
        }
        let (i0, t0) = cell(self, b, 0);
        let (i1, t1) = cell(self, b, 1);
        let n1 = i64::from(def.lengths[1]);
        let s0 = if def.lengths[0] > 1 { n1 } else { 0 };
        let s1 = i64::from(n1 > 1);
        let row = b.ins().imul_imm_u(i0, n1);
        let base = b.ins().iadd(values, row);
        let base = b.ins().iadd(base, i1);
        let corner = |b: &mut FunctionBuilder<'_>, k: i64| {
            let at = b.ins().iadd_imm_u(base, k);
            value(b, at)
        };
        let (v00, v10, v01, v11) = (corner(b, 0), corner(b, s0), corner(b, s1), corner(b, s0 + s1));
        let u0 = b.ins().fsub(one, t0);
        let u1 = b.ins().fsub(one, t1);
        let mut y = zero;
        for (a, c, v) in [(u0, u1, v00), (t0, u1, v10), (u0, t1, v01), (t0, t1, v11)] {
            let w = b.ins().fmul(a, c);
            let m = b.ins().fmul(w, v);
            y = b.ins().fadd(y, m);
        }
        y
    }

    /// Emits one operation; returns the "outside the breakpoints" flag of a `Locate`.
    fn op(&mut self, b: &mut FunctionBuilder<'_>, p: &Program<'static, f64>, op: &Op) -> Option<Value> {
        let un = |g: &mut Self,
                  b: &mut FunctionBuilder<'_>,
                  d: u16,
                  a: u16,
                  f: &dyn Fn(&mut FunctionBuilder<'_>, Value) -> Value| {
            let x = g.load(b, a);
            let v = f(b, x);
            g.store(b, d, v);
        };
        let bin = |g: &mut Self,
                   b: &mut FunctionBuilder<'_>,
                   d: u16,
                   a: u16,
                   c: u16,
                   f: &dyn Fn(&mut FunctionBuilder<'_>, Value, Value) -> Value| {
            let (x, y) = (g.load(b, a), g.load(b, c));
            let v = f(b, x, y);
            g.store(b, d, v);
        };
        let cmp = |g: &mut Self, b: &mut FunctionBuilder<'_>, d: u16, a: u16, c: u16, cc: FloatCC| {
            let (x, y) = (g.load(b, a), g.load(b, c));
            let f = b.ins().fcmp(cc, x, y);
            let v = g.flag(b, f);
            g.store(b, d, v);
        };
        let lib = |g: &mut Self, b: &mut FunctionBuilder<'_>, d: u16, a: u16, name: &str| {
            let x = g.load(b, a);
            let v = g.call1(b, name, x);
            g.store(b, d, v);
        };
        match *op {
            Op::Copy(d, a) => un(self, b, d, a, &|_, x| x),
            Op::Neg(d, a) => un(self, b, d, a, &|b, x| b.ins().fneg(x)),
            Op::Abs(d, a) => un(self, b, d, a, &|b, x| b.ins().fabs(x)),
            Op::Sqrt(d, a) => un(self, b, d, a, &|b, x| b.ins().sqrt(x)),
            Op::Sin(d, a) => lib(self, b, d, a, "dasmat_sin"),
            Op::Cos(d, a) => lib(self, b, d, a, "dasmat_cos"),
            Op::Tan(d, a) => lib(self, b, d, a, "dasmat_tan"),
            Op::Asin(d, a) => lib(self, b, d, a, "dasmat_asin"),
            Op::Acos(d, a) => lib(self, b, d, a, "dasmat_acos"),
            Op::Atan(d, a) => lib(self, b, d, a, "dasmat_atan"),
            Op::Exp(d, a) => lib(self, b, d, a, "dasmat_exp"),
            Op::Ln(d, a) => lib(self, b, d, a, "dasmat_ln"),
            Op::Log10(d, a) => lib(self, b, d, a, "dasmat_log10"),
            Op::Floor(d, a) => lib(self, b, d, a, "dasmat_floor"),
            Op::Ceil(d, a) => {
                // −⌊−a⌋, as the interpreter computes it.
                let x = self.load(b, a);
                let n = b.ins().fneg(x);
                let f = self.call1(b, "dasmat_floor", n);
                let v = b.ins().fneg(f);
                self.store(b, d, v);
            }
            Op::Not(d, a) => {
                let x = self.load(b, a);
                let zero = b.ins().f64const(0.0);
                let c = b.ins().fcmp(FloatCC::Equal, x, zero);
                let v = self.flag(b, c);
                self.store(b, d, v);
            }
            Op::Add(d, a, c) => bin(self, b, d, a, c, &|b, x, y| b.ins().fadd(x, y)),
            Op::Sub(d, a, c) => bin(self, b, d, a, c, &|b, x, y| b.ins().fsub(x, y)),
            Op::Mul(d, a, c) => bin(self, b, d, a, c, &|b, x, y| b.ins().fmul(x, y)),
            Op::Div(d, a, c) => bin(self, b, d, a, c, &|b, x, y| b.ins().fdiv(x, y)),
            Op::Pow(d, a, c) => {
                let (x, y) = (self.load(b, a), self.load(b, c));
                let v = self.call2(b, "dasmat_pow", x, y);
                self.store(b, d, v);
            }
            Op::Atan2(d, a, c) => {
                let (x, y) = (self.load(b, a), self.load(b, c));
                let v = self.call2(b, "dasmat_atan2", x, y);
                self.store(b, d, v);
            }
            // The core's min and max: the other value only when it compares smaller (larger),
            // so a NaN in the first operand is kept.
            Op::Min(d, a, c) => bin(self, b, d, a, c, &|b, x, y| {
                let lt = b.ins().fcmp(FloatCC::LessThan, y, x);
                b.ins().select(lt, y, x)
            }),
            Op::Max(d, a, c) => bin(self, b, d, a, c, &|b, x, y| {
                let gt = b.ins().fcmp(FloatCC::GreaterThan, y, x);
                b.ins().select(gt, y, x)
            }),
            Op::Rem(d, a, c) => {
                // a − b ⌊a/b⌋.
                let (x, y) = (self.load(b, a), self.load(b, c));
                let q = b.ins().fdiv(x, y);
                let f = self.call1(b, "dasmat_floor", q);
                let m = b.ins().fmul(y, f);
                let v = b.ins().fsub(x, m);
                self.store(b, d, v);
            }
            Op::Lt(d, a, c) => cmp(self, b, d, a, c, FloatCC::LessThan),
            Op::Le(d, a, c) => cmp(self, b, d, a, c, FloatCC::LessThanOrEqual),
            Op::Gt(d, a, c) => cmp(self, b, d, a, c, FloatCC::GreaterThan),
            Op::Ge(d, a, c) => cmp(self, b, d, a, c, FloatCC::GreaterThanOrEqual),
            Op::Eq(d, a, c) => cmp(self, b, d, a, c, FloatCC::Equal),
            Op::Ne(d, a, c) => cmp(self, b, d, a, c, FloatCC::NotEqual),
            Op::And(d, a, c) | Op::Or(d, a, c) => {
                let (x, y) = (self.load(b, a), self.load(b, c));
                let (tx, ty) = (self.truth(b, x), self.truth(b, y));
                let t = if matches!(op, Op::And(..)) {
                    b.ins().band(tx, ty)
                } else {
                    b.ins().bor(tx, ty)
                };
                let v = self.flag(b, t);
                self.store(b, d, v);
            }
            Op::MulAdd(d, a, c, e) => {
                let (x, y, z) = (self.load(b, a), self.load(b, c), self.load(b, e));
                let m = b.ins().fmul(x, y);
                let v = b.ins().fadd(m, z);
                self.store(b, d, v);
            }
            Op::Select(d, c, a, e) => {
                let cond = self.load(b, c);
                let (x, y) = (self.load(b, a), self.load(b, e));
                let t = self.truth(b, cond);
                let v = b.ins().select(t, x, y);
                self.store(b, d, v);
            }
            Op::Locate(d, a, set) => {
                if let Some(outside) = self.locate_inline(b, p, (d, a, set)) {
                    return Some(outside);
                }
                let args = [self.cx, self.regs];
                let (dv, av, sv) = (
                    b.ins().iconst(I32, i64::from(d)),
                    b.ins().iconst(I32, i64::from(a)),
                    b.ins().iconst(I32, i64::from(set)),
                );
                let call = b
                    .ins()
                    .call(self.refs["dasmat_locate"], &[args[0], args[1], dv, av, sv]);
                // The helper wrote `d` and `d + 1` in the register file.
                self.remember(d, None);
                self.remember(d.wrapping_add(1), None);
                return Some(b.inst_results(call)[0]);
            }
            Op::Table(d, t) if inline_table(p, t).is_some() => {
                let y = self.table_inline(b, p, &p.tables[t as usize]);
                self.store(b, d, y);
            }
            Op::Table(d, t) => {
                let (dv, tv) = (b.ins().iconst(I32, i64::from(d)), b.ins().iconst(I32, i64::from(t)));
                b.ins().call(self.refs["dasmat_table"], &[self.cx, self.regs, dv, tv]);
                // The helper wrote `d` in the register file.
                self.remember(d, None);
            }
            Op::Dot(d, first, count) => {
                let pairs = p
                    .pairs
                    .get(first as usize..first as usize + count as usize)
                    .unwrap_or(&[]);
                let mut acc = b.ins().f64const(0.0);
                for (k, &(x, y)) in pairs.iter().enumerate() {
                    let (x, y) = (self.load(b, x), self.load(b, y));
                    let m = b.ins().fmul(x, y);
                    acc = if k == 0 { m } else { b.ins().fadd(m, acc) };
                }
                self.store(b, d, acc);
            }
            Op::DotK(d, first, count, bias) => {
                let terms = p
                    .terms
                    .get(first as usize..first as usize + count as usize)
                    .unwrap_or(&[]);
                let mut acc = b.ins().f64const(0.0);
                for (k, &(x, c)) in terms.iter().enumerate() {
                    let c = b.ins().f64const(c);
                    acc = if k == 0 && bias != 0 {
                        c
                    } else {
                        let x = self.load(b, x);
                        let m = b.ins().fmul(x, c);
                        if k == 0 {
                            m
                        } else {
                            b.ins().fadd(m, acc)
                        }
                    };
                }
                self.store(b, d, acc);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::load;
    use crate::definition::data_aircraft::DataAircraft;
    use crate::model::AnyAircraft;
    use dasmat_core::calc::{BreakpointSet, Op, TableDef, MAX_DIMS, NONE};
    use dasmat_core::wind::WindInput;
    use std::path::Path;

    /// A pseudo-random sequence (xorshift), for states around the trim.
    fn rng(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    /// The aircraft's evaluations with machine code against the interpreter's, bit for bit:
    /// ẋ, the envelope flags and (as their exact decimal forms) every other result. The code
    /// is compiled here, whatever DASMAT_JIT says, leaving every register or (`for_outputs`)
    /// only those the core reads, as a loaded aircraft is compiled.
    fn same_bits<const K: usize, const N: usize>(name: &str, loaded: &DataAircraft<K, N>, for_outputs: bool) -> usize {
        let mut a = *loaded;
        for (p, outputs) in programs_with_outputs(&mut a) {
            let made = if for_outputs {
                compile_for_outputs(p, &outputs)
            } else {
                compile(p)
            };
            let native = made.unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(native.outputs_only(), for_outputs, "{name}: a program fell back");
            p.native = Some(native);
        }
        let a = &a;
        let interp = interpreted(a);
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut n = 0;
        for _ in 0..2000 {
            let mut x = [0.0; N];
            x[0] = 40.0 + 160.0 * (rng(&mut seed) + 1.0);
            for (i, xi) in x.iter_mut().enumerate().skip(1) {
                *xi = match i {
                    1 => 0.4 * rng(&mut seed),
                    2 => 0.3 * rng(&mut seed),
                    11 => 6000.0 * (rng(&mut seed) + 1.0),
                    _ => rng(&mut seed),
                };
            }
            let mut u = [0.0; crate::definition::data_aircraft::MAX_CONTROLS];
            for (k, c) in a.used_controls().iter().enumerate() {
                let f = 0.5 * (rng(&mut seed) + 1.0);
                u[k] = c.min + f * (c.max - c.min);
            }
            let wind = WindInput::CALM;
            let (ea, eb) = (a.evaluate(&x, &u, &wind), interp.evaluate(&x, &u, &wind));
            match (ea, eb) {
                (Ok(p), Ok(q)) => {
                    for i in 0..N {
                        assert_eq!(
                            p.xdot[i].to_bits(),
                            q.xdot[i].to_bits(),
                            "{name}: state {i} at {x:?} {u:?}"
                        );
                    }
                    assert_eq!(p.envelope, q.envelope, "{name}: envelope flags");
                    assert_eq!(format!("{p:?}"), format!("{q:?}"), "{name}: results at {x:?} {u:?}");
                    n += 1;
                }
                (Err(p), Err(q)) => assert_eq!(format!("{p}"), format!("{q}")),
                (p, q) => panic!("{name}: {:?} vs {:?}", p.is_ok(), q.is_ok()),
            }
        }
        n
    }

    #[test]
    fn machine_code_gives_the_interpreters_bits_for_every_built_in_aircraft() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../aircraft");
        for name in ["beaver-file", "f16", "twin", "glider"] {
            for o in [false, true] {
                let n = match load(&dir.join(format!("{name}.toml"))).unwrap().1 {
                    AnyAircraft::Data0(a) => same_bits(name, &a, o),
                    AnyAircraft::Data1(a) => same_bits(name, &a, o),
                    AnyAircraft::Data2(a) => same_bits(name, &a, o),
                    AnyAircraft::Data3(a) => same_bits(name, &a, o),
                    _ => panic!("{name}: a file gave a hand-written aircraft"),
                };
                assert!(n > 1000, "{name}: only {n} of 2000 states evaluated");
            }
        }
    }

    #[test]
    fn every_operation_gives_the_interpreters_bits_on_hostile_values() {
        // Inputs 0..6: ordinary, negative, zero, NaN, +inf, a tiny and a large value.
        let values = [1.7, -2.3, 0.0, f64::NAN, f64::INFINITY, 1e-300, 3e300];
        let mut ops = vec![];
        let two = |f: fn(u16, u16, u16) -> Op| -> Vec<Op> {
            let mut v = vec![];
            for a in 0..7 {
                for b in 0..7 {
                    v.push(f(0, a, b));
                }
            }
            v
        };
        let one = |f: fn(u16, u16) -> Op| -> Vec<Op> { (0..7).map(|a| f(0, a)).collect() };
        for f in [
            Op::Copy,
            Op::Neg,
            Op::Abs,
            Op::Sqrt,
            Op::Sin,
            Op::Cos,
            Op::Tan,
            Op::Asin,
            Op::Acos,
            Op::Atan,
            Op::Exp,
            Op::Ln,
            Op::Log10,
            Op::Floor,
            Op::Ceil,
            Op::Not,
        ] {
            ops.extend(one(f));
        }
        for f in [
            Op::Add,
            Op::Sub,
            Op::Mul,
            Op::Div,
            Op::Pow,
            Op::Atan2,
            Op::Min,
            Op::Max,
            Op::Rem,
            Op::Lt,
            Op::Le,
            Op::Gt,
            Op::Ge,
            Op::Eq,
            Op::Ne,
            Op::And,
            Op::Or,
        ] {
            ops.extend(two(f));
        }
        for a in 0..7 {
            for b in 0..7 {
                ops.push(Op::MulAdd(0, a, b, (a + b) % 7));
                ops.push(Op::Select(0, a, b, (a + 1) % 7));
            }
        }
        // Each operation on its own, writing register 8 (registers 0..7 are inputs).
        for op in ops {
            let mut op = op;
            let (d, _, _) = op.operands();
            assert_eq!(d, 0);
            op = remap(op);
            let list: &'static [Op] = Box::leak(vec![op].into_boxed_slice());
            let mut p = Program::<f64>::empty(7);
            p.ops = list;
            p.registers = 9;
            let native = compile(&p).unwrap_or_else(|e| panic!("{op:?}: {e}"));
            let mut q = p;
            q.native = Some(native);
            let run = |prog: &Program<'static, f64>| {
                prog.with_registers::<64, _>(|r| r[..7].copy_from_slice(&values), |r, out| (r[8], out))
            };
            let (a, b) = (run(&p), run(&q));
            assert!(
                a.0.to_bits() == b.0.to_bits() || (a.0.is_nan() && b.0.is_nan()),
                "{op:?}: interpreter {} vs machine code {}",
                a.0,
                b.0
            );
            assert_eq!(a.1, b.1);
        }
    }

    #[test]
    fn changed_copies_are_interpreted_and_refused_programs_not_compiled() {
        let leak = |ops: Vec<Op>| -> &'static [Op] { Box::leak(ops.into_boxed_slice()) };
        let mut p = Program::<f64>::empty(7);
        p.ops = leak(vec![Op::Add(8, 0, 1)]);
        p.registers = 9;
        let n = compile(&p).unwrap();
        assert!(n.is_for(&p));
        let mut q = p;
        q.native = Some(n);
        let run = |prog: &Program<'static, f64>| {
            prog.with_registers::<64, _>(
                |x| {
                    x[0] = 5.0;
                    x[1] = 2.0;
                },
                |x, _| x[8],
            )
        };
        assert_eq!(run(&q), 7.0);
        // A copy given other operations keeps the code's field but is interpreted.
        let mut r = q;
        r.ops = leak(vec![Op::Sub(8, 0, 1)]);
        assert!(!n.is_for(&r));
        assert_eq!(run(&r), 3.0, "stale machine code ran");
        let mut s = q;
        s.registers = 100;
        assert!(!n.is_for(&s));
        // What `validate` refuses (a destination outside the file) is never compiled.
        let mut bad = Program::<f64>::empty(7);
        bad.ops = leak(vec![Op::Add(9, 0, 1)]);
        bad.registers = 9;
        let e = compile(&bad).unwrap_err();
        assert!(e.contains("program refused"), "{e}");
    }

    #[test]
    fn code_for_outputs_holds_its_constants_and_leaves_only_the_outputs() {
        // r9 = r0 + c7, r10 = r9 · c8, output r10 and the constant r8 itself.
        let constants: &'static [f64] = Box::leak(vec![0.25, 3.0].into_boxed_slice());
        let mut p = Program::<f64>::empty(7);
        p.ops = Box::leak(vec![Op::Add(9, 0, 7), Op::Mul(10, 9, 8)].into_boxed_slice());
        p.constants = constants;
        p.first_constant = 7;
        p.registers = 11;
        let n = compile_for_outputs(&p, &[10, 8, NONE]).unwrap();
        assert!(n.outputs_only() && n.is_for(&p));
        let mut q = p;
        q.native = Some(n);
        let file = |prog: &Program<'static, f64>| prog.with_registers::<64, _>(|x| x[0] = 2.0, |x, _| x[..11].to_vec());
        let got = file(&q);
        // The outputs as the interpreter computes them; r9 is not left, nor the unread c7.
        assert_eq!((got[10], got[8]), (6.75, 3.0));
        assert_eq!((got[9], got[7]), (0.0, 0.0), "only the outputs are left: {got:?}");
        assert_eq!(file(&p)[9], 2.25, "the interpreter leaves every register");
        // `run`, which promises every register, interprets.
        let mut regs = [0.0; 11];
        regs[0] = 2.0;
        q.run(&mut regs);
        assert_eq!((regs[9], regs[10], regs[7]), (2.25, 6.75, 0.25));
        // A copy given other constants is interpreted, with those constants.
        let mut r = q;
        r.constants = Box::leak(vec![0.5, 3.0].into_boxed_slice());
        assert!(!n.is_for(&r));
        assert_eq!(file(&r)[10], 7.5, "stale constants in the code");
        // A program with a helper that reads the register file (a table of three dimensions)
        // is compiled to leave every register.
        let mut t = Program::<f64>::empty(7);
        t.numbers =
            Box::leak(vec![0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0].into_boxed_slice());
        let mut located = [0u16; MAX_DIMS];
        located[1] = 2;
        located[2] = 4;
        let mut lengths = [0u16; MAX_DIMS];
        lengths[..3].copy_from_slice(&[2, 2, 2]);
        t.tables = Box::leak(
            vec![TableDef {
                dims: 3,
                located,
                lengths,
                values: 6,
            }]
            .into_boxed_slice(),
        );
        t.ops = Box::leak(vec![Op::Table(7, 0)].into_boxed_slice());
        t.registers = 8;
        let n = compile_for_outputs(&t, &[7]).unwrap();
        assert!(!n.outputs_only(), "a register-file helper must see every register");
    }

    #[test]
    fn tables_in_line_give_the_interpreters_bits_for_any_index() {
        // A 3 × 4 table and a 5-point one in a store with numbers beyond both (read where an
        // index leaves its table but not the store, as the interpreter reads them).
        let numbers: Vec<f64> = (0..40).map(|k| (k as f64 * 0.37).sin() * 10.0 - 3.0).collect();
        let numbers: &'static [f64] = Box::leak(numbers.into_boxed_slice());
        let mut located = [0u16; MAX_DIMS];
        located[1] = 2;
        let mut lengths = [0u16; MAX_DIMS];
        lengths[0] = 3;
        lengths[1] = 4;
        let two = TableDef {
            dims: 2,
            located,
            lengths,
            values: 5,
        };
        let mut lengths1 = [0u16; MAX_DIMS];
        lengths1[0] = 5;
        let one = TableDef {
            dims: 1,
            located,
            lengths: lengths1,
            values: 30,
        };
        let tables: &'static [TableDef] = Box::leak(vec![two, one].into_boxed_slice());
        let ops: &'static [Op] = Box::leak(vec![Op::Table(4, 0), Op::Table(5, 1)].into_boxed_slice());
        let mut p = Program::<f64>::empty(4);
        p.numbers = numbers;
        p.tables = tables;
        p.ops = ops;
        p.registers = 6;
        let q = with_code(p);
        let indexes = [0.0, 1.0, 2.0, 3.0, 7.0, 39.0, 1e300, -1.0, f64::NAN, 2.5, f64::INFINITY];
        let fractions = [0.25, 0.0, 1.0, -0.5, 1.5, f64::NAN, -0.0];
        let mut n = 0;
        for &i0 in &indexes {
            for &i1 in &indexes {
                for &t0 in &fractions {
                    for &t1 in &fractions {
                        let run = |prog: &Program<'static, f64>| {
                            prog.with_registers::<64, _>(
                                |r| r[..4].copy_from_slice(&[i0, t0, i1, t1]),
                                |r, _| (r[4], r[5]),
                            )
                        };
                        let (a, b) = (run(&p), run(&q));
                        for (x, y) in [(a.0, b.0), (a.1, b.1)] {
                            assert!(
                                x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                                "index ({i0}, {i1}), fraction ({t0}, {t1}): interpreter {x} vs machine code {y}"
                            );
                        }
                        n += 1;
                    }
                }
            }
        }
        assert_eq!(n, indexes.len() * indexes.len() * fractions.len() * fractions.len());
    }

    #[test]
    fn locations_in_line_give_the_interpreters_bits_for_any_value() {
        use dasmat_core::calc::{BreakpointSet, TableDef, MAX_DIMS};
        // Sets: the F-16's α (12 even points), 5 uneven ones, 2 points, 1 point (the helper's
        // case) and 65 points (beyond the in-line limit). (A set past the store's end is
        // refused by `validate` before anything is compiled.)
        let mut numbers: Vec<f64> = (0..12).map(|k| -10.0 + 5.0 * k as f64).collect();
        numbers.extend([-1.0, -0.999, 0.3, 2.0, 40.0]);
        numbers.extend([0.1, 0.7]);
        numbers.push(3.0);
        numbers.extend((0..65).map(|k| k as f64 * 0.1));
        let sets = [(0, 12), (12, 5), (17, 2), (19, 1), (20, 65)];
        let rules = [
            Extrapolate::Neither,
            Extrapolate::Min,
            Extrapolate::Max,
            Extrapolate::Both,
        ];
        let numbers: &'static [f64] = Box::leak(numbers.into_boxed_slice());
        let mut xs: Vec<f64> = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 1e300, -1e300];
        for &v in numbers {
            xs.extend([
                v,
                v + v.abs().max(1.0) * 1e-15,
                v - v.abs().max(1.0) * 1e-15,
                v + 0.37,
                v - 2.6,
            ]);
        }
        let mut lengths = [0u16; MAX_DIMS];
        lengths[0] = 12;
        let table = TableDef {
            dims: 1,
            located: [1, 0, 0, 0, 0, 0],
            lengths,
            values: 20,
        };
        let mut checked = 0;
        for rule in rules {
            let breakpoints: Vec<BreakpointSet> = sets
                .iter()
                .map(|&(offset, len)| BreakpointSet {
                    offset,
                    len,
                    extrapolate: rule,
                })
                .collect();
            let breakpoints: &'static [BreakpointSet] = Box::leak(breakpoints.into_boxed_slice());
            // Input in register 0; set k located into registers 1 + 2k, 2 + 2k; the first
            // location read by a table (the in-line index handed on) into register 11.
            let mut ops: Vec<Op> = (0..sets.len() as u16).map(|k| Op::Locate(1 + 2 * k, 0, k)).collect();
            ops.push(Op::Table(11, 0));
            let ops: &'static [Op] = Box::leak(ops.into_boxed_slice());
            let tables: &'static [TableDef] = Box::leak(vec![table].into_boxed_slice());
            let mut p = Program::<f64>::empty(1);
            p.numbers = numbers;
            p.breakpoints = breakpoints;
            p.tables = tables;
            p.ops = ops;
            p.registers = 12;
            let q = with_code(p);
            for &x in &xs {
                let run = |prog: &Program<'static, f64>| {
                    prog.with_registers::<64, _>(|r| r[0] = x, |r, out| (r[..12].to_vec(), out))
                };
                let (a, b) = (run(&p), run(&q));
                for (k, (u, v)) in a.0.iter().zip(&b.0).enumerate() {
                    assert!(
                        u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan()),
                        "{rule:?}, x = {x}: register {k}: interpreter {u} vs machine code {v}"
                    );
                }
                assert_eq!(a.1, b.1, "{rule:?}, x = {x}: outside flag");
                checked += 1;
            }
        }
        assert_eq!(checked, 4 * xs.len());
    }

    /// A copy of `p` that runs its machine code.
    fn with_code(p: Program<'static, f64>) -> Program<'static, f64> {
        let mut q = p;
        q.native = Some(compile(&p).unwrap());
        q
    }

    /// The operation with its destination moved to register 8.
    fn remap(op: Op) -> Op {
        match op {
            Op::Copy(_, a) => Op::Copy(8, a),
            Op::Neg(_, a) => Op::Neg(8, a),
            Op::Abs(_, a) => Op::Abs(8, a),
            Op::Sqrt(_, a) => Op::Sqrt(8, a),
            Op::Sin(_, a) => Op::Sin(8, a),
            Op::Cos(_, a) => Op::Cos(8, a),
            Op::Tan(_, a) => Op::Tan(8, a),
            Op::Asin(_, a) => Op::Asin(8, a),
            Op::Acos(_, a) => Op::Acos(8, a),
            Op::Atan(_, a) => Op::Atan(8, a),
            Op::Exp(_, a) => Op::Exp(8, a),
            Op::Ln(_, a) => Op::Ln(8, a),
            Op::Log10(_, a) => Op::Log10(8, a),
            Op::Floor(_, a) => Op::Floor(8, a),
            Op::Ceil(_, a) => Op::Ceil(8, a),
            Op::Not(_, a) => Op::Not(8, a),
            Op::Add(_, a, b) => Op::Add(8, a, b),
            Op::Sub(_, a, b) => Op::Sub(8, a, b),
            Op::Mul(_, a, b) => Op::Mul(8, a, b),
            Op::Div(_, a, b) => Op::Div(8, a, b),
            Op::Pow(_, a, b) => Op::Pow(8, a, b),
            Op::Atan2(_, a, b) => Op::Atan2(8, a, b),
            Op::Min(_, a, b) => Op::Min(8, a, b),
            Op::Max(_, a, b) => Op::Max(8, a, b),
            Op::Rem(_, a, b) => Op::Rem(8, a, b),
            Op::Lt(_, a, b) => Op::Lt(8, a, b),
            Op::Le(_, a, b) => Op::Le(8, a, b),
            Op::Gt(_, a, b) => Op::Gt(8, a, b),
            Op::Ge(_, a, b) => Op::Ge(8, a, b),
            Op::Eq(_, a, b) => Op::Eq(8, a, b),
            Op::Ne(_, a, b) => Op::Ne(8, a, b),
            Op::And(_, a, b) => Op::And(8, a, b),
            Op::Or(_, a, b) => Op::Or(8, a, b),
            Op::MulAdd(_, a, b, c) => Op::MulAdd(8, a, b, c),
            Op::Select(_, c, a, b) => Op::Select(8, c, a, b),
            other => other,
        }
    }

    fn leak<T>(v: Vec<T>) -> &'static [T] {
        Box::leak(v.into_boxed_slice())
    }

    /// An index below `n` from the sequence.
    fn ri(seed: &mut u64, n: usize) -> usize {
        (((rng(seed) + 1.0) * 0.5 * n as f64) as usize).min(n - 1)
    }

    /// Random programs that `validate` accepts (arithmetic, selections, dot products,
    /// locations in sets of 1, 2, 3, 5 and 70 points, tables of 1 to 3 dimensions) compiled for
    /// random outputs (NONE, beyond the file, inputs, constants, repeated): the outputs and the
    /// "outside" flag are the interpreter's bit for bit, with the caller writing its inputs
    /// only or (half the runs) registers past them too; a program with a helper that reads
    /// the register file is compiled to leave every register; `run` leaves every register as
    /// the interpreter does. (Written by the review of the code for outputs.)
    #[test]
    fn random_programs_for_outputs_give_the_interpreters_outputs() {
        let mut seed = 0x1234_5678_9abc_def1u64;
        let (inputs, temps_end, regs) = (6u16, 24u16, 30u16);
        // numbers: sets of 1, 2, 3, 5, 70 points, then table values
        let mut numbers: Vec<f64> = vec![0.5];
        numbers.extend([-1.0, 1.0]);
        numbers.extend([-1.0, 0.0, 2.0]);
        numbers.extend([-2.0, -0.5, 0.0, 0.3, 1.5]);
        numbers.extend((0..70).map(|k| -3.0 + k as f64 * 0.1));
        let tv = numbers.len() as u32;
        numbers.extend((0..40).map(|k| (k as f64 * 0.77).sin()));
        let numbers = leak(numbers);
        let sets_def = [(0u32, 1u16), (1, 2), (3, 3), (6, 5), (11, 70)];
        let rules = [
            Extrapolate::Neither,
            Extrapolate::Min,
            Extrapolate::Max,
            Extrapolate::Both,
        ];
        let (mut checked, mut outs_only, mut full) = (0, 0, 0);
        for iter in 0..1500 {
            let allow_fallback = iter % 3 == 0;
            let breakpoints = leak(
                sets_def
                    .iter()
                    .map(|&(offset, len)| BreakpointSet {
                        offset,
                        len,
                        extrapolate: rules[ri(&mut seed, 4)],
                    })
                    .collect::<Vec<_>>(),
            );
            let mut tables = vec![];
            for dims in [1u8, 2, 1, 2, 3] {
                let mut located = [0u16; MAX_DIMS];
                let mut lengths = [0u16; MAX_DIMS];
                for k in 0..dims as usize {
                    located[k] = ri(&mut seed, (regs - 1) as usize) as u16;
                    lengths[k] = 1 + ri(&mut seed, 3) as u16;
                }
                tables.push(TableDef {
                    dims: dims as _,
                    located,
                    lengths,
                    values: tv + ri(&mut seed, 10) as u32,
                });
            }
            let tables = leak(tables);
            let nconst = 6usize;
            let constants = leak(
                (0..nconst)
                    .map(|_| (rng(&mut seed) * 4.0 * 8.0).round() / 8.0)
                    .collect::<Vec<f64>>(),
            );
            let mut pairs = vec![];
            let mut terms = vec![];
            let mut ops = vec![];
            let nops = 1 + ri(&mut seed, 14);
            let src = |s: &mut u64| ri(s, regs as usize) as u16;
            for _ in 0..nops {
                let d = inputs + ri(&mut seed, (temps_end - inputs) as usize) as u16;
                let (a, b, c) = (src(&mut seed), src(&mut seed), src(&mut seed));
                let op = match ri(&mut seed, 16) {
                    0 => Op::Add(d, a, b),
                    1 => Op::Mul(d, a, b),
                    2 => Op::Sub(d, a, b),
                    3 => Op::Div(d, a, b),
                    4 => Op::Select(d, a, b, c),
                    5 => Op::Min(d, a, b),
                    6 => Op::Copy(d, a),
                    7 => Op::Sin(d, a),
                    8 => Op::MulAdd(d, a, b, c),
                    9 => Op::Gt(d, a, b),
                    10 | 11 => {
                        let d = d.min(temps_end - 2);
                        let set = if allow_fallback {
                            ri(&mut seed, 5)
                        } else {
                            1 + ri(&mut seed, 3)
                        };
                        Op::Locate(d, a, set as u16)
                    }
                    12 | 13 => {
                        let t = if allow_fallback {
                            ri(&mut seed, 5)
                        } else {
                            ri(&mut seed, 4)
                        };
                        Op::Table(d, t as u16)
                    }
                    14 => {
                        let f = pairs.len() as u16;
                        let n = ri(&mut seed, 3) as u16;
                        for _ in 0..n {
                            pairs.push((src(&mut seed), src(&mut seed)));
                        }
                        Op::Dot(d, f, n)
                    }
                    _ => {
                        let f = terms.len() as u16;
                        let n = ri(&mut seed, 3) as u16;
                        for _ in 0..n {
                            terms.push((src(&mut seed), rng(&mut seed)));
                        }
                        Op::DotK(d, f, n, ri(&mut seed, 2) as u16)
                    }
                };
                ops.push(op);
            }
            let mut p = Program::<f64>::empty(inputs);
            p.ops = leak(ops);
            p.constants = constants;
            p.first_constant = temps_end;
            p.registers = regs;
            p.numbers = numbers;
            p.breakpoints = breakpoints;
            p.tables = tables;
            p.pairs = leak(pairs);
            p.terms = leak(terms);
            if p.validate::<64>().is_err() {
                continue;
            }
            // outputs: random registers including NONE, >= regs, inputs, constants, duplicates
            let mut outputs = vec![];
            for _ in 0..(1 + ri(&mut seed, 8)) {
                outputs.push(match ri(&mut seed, 10) {
                    0 => NONE,
                    1 => regs + ri(&mut seed, 40) as u16,
                    _ => ri(&mut seed, regs as usize) as u16,
                });
            }
            if ri(&mut seed, 2) == 0 {
                outputs.extend(outputs.clone());
            }
            let n = compile_for_outputs(&p, &outputs).unwrap();
            assert_eq!(n.outputs_only(), !reads_register_file(&p));
            if n.outputs_only() {
                outs_only += 1
            } else {
                full += 1
            }
            let mut q = p;
            q.native = Some(n);
            for trial in 0..8 {
                let vals: Vec<f64> = (0..regs)
                    .map(|_| match ri(&mut seed, 8) {
                        0 => f64::NAN,
                        1 => 0.0,
                        2 => (rng(&mut seed) * 4.0).round(),
                        _ => rng(&mut seed) * 3.0,
                    })
                    .collect();
                // Half the trials: the caller also writes past its inputs (temps and a constant), as a load of 10 controls into a program with fewer does.
                let past = trial % 2 == 1;
                let run = |prog: &Program<'static, f64>| {
                    prog.with_registers::<64, _>(
                        |r| {
                            let end = if past { 27 } else { inputs as usize };
                            r[..end].copy_from_slice(&vals[..end]);
                        },
                        |r, out| (outputs.iter().map(|&o| Program::read(r, o)).collect::<Vec<f64>>(), out),
                    )
                };
                let (x, y) = (run(&p), run(&q));
                for (k, (u, v)) in x.0.iter().zip(&y.0).enumerate() {
                    assert!(
                        u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan()),
                        "iter {iter} output r{} interp {u} code {v}\n{:?}\noutputs {:?} vals {:?} past {past}",
                        outputs[k],
                        p.ops,
                        outputs,
                        vals
                    );
                }
                assert_eq!(x.1, y.1, "outside flag, iter {iter}");
                // run() must interpret (every register)
                let mut ra = vals.clone();
                let mut rb = vals.clone();
                let oa = p.run(&mut ra);
                let ob = q.run(&mut rb);
                assert_eq!(oa, ob);
                for (u, v) in ra.iter().zip(&rb) {
                    assert!(u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan()));
                }
                checked += 1;
            }
        }
        println!("{checked} runs of random programs: {outs_only} compiled for outputs, {full} leaving every register");
        assert!(outs_only > 250 && full > 25, "{outs_only} and {full}");
    }
}
