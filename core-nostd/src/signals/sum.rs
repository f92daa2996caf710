use super::{InputSignal, PiecewiseLinear, Signal, SignalError};
use crate::Scalar;

/// One term of a [`Sum`]: a basic signal or a table of capacity `CAP`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Term<S, const CAP: usize> {
    /// A basic signal.
    Basic(Signal<S>),
    /// A piecewise-linear table.
    Table(PiecewiseLinear<S, CAP>),
}

impl<S: Scalar, const CAP: usize> InputSignal<S> for Term<S, CAP> {
    fn value(&self, t: S) -> S {
        match self {
            Self::Basic(s) => s.value(t),
            Self::Table(s) => s.value(t),
        }
    }
}

/// The sum of up to `K` terms, e.g. a trim value plus a doublet plus a 3211.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sum<S, const K: usize, const CAP: usize> {
    terms: [Option<Term<S, CAP>>; K],
    len: usize,
}

impl<S: Scalar, const K: usize, const CAP: usize> Default for Sum<S, K, CAP> {
    fn default() -> Self {
        Self {
            terms: [None; K],
            len: 0,
        }
    }
}

impl<S: Scalar, const K: usize, const CAP: usize> Sum<S, K, CAP> {
    /// An empty sum (value 0).
    pub fn new() -> Self {
        Self::default()
    }
    /// Adds a basic signal, after checking its parameters.
    pub fn push(&mut self, s: Signal<S>) -> Result<(), SignalError> {
        s.validate()?;
        self.push_term(Term::Basic(s))
    }
    /// Adds a term.
    pub fn push_term(&mut self, term: Term<S, CAP>) -> Result<(), SignalError> {
        let slot = self.terms.get_mut(self.len).ok_or(SignalError::Full)?;
        *slot = Some(term);
        self.len += 1;
        Ok(())
    }
    /// Number of terms.
    pub fn len(&self) -> usize {
        self.len
    }
    /// True when there are no terms.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

impl<S: Scalar, const K: usize, const CAP: usize> InputSignal<S> for Sum<S, K, CAP> {
    fn value(&self, t: S) -> S {
        self.terms
            .iter()
            .flatten()
            .fold(S::ZERO, |acc, term| acc + term.value(t))
    }
}
