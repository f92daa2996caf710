use super::{InputSignal, PiecewiseLinear, Signal, SignalError};
use crate::Scalar;
use heapless::Vec;

/// One term of a [`Sum`]: a basic signal or a table of capacity `CAP`.
#[derive(Clone, Debug, PartialEq)]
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
#[derive(Clone, Debug, PartialEq)]
pub struct Sum<S, const K: usize, const CAP: usize> {
    terms: Vec<Term<S, CAP>, K>,
}

impl<S: Scalar, const K: usize, const CAP: usize> Default for Sum<S, K, CAP> {
    fn default() -> Self {
        Self { terms: Vec::new() }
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
        self.terms.push(term).map_err(|_| SignalError::Full)
    }
    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    /// True when there are no terms.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
}

impl<S: Scalar, const K: usize, const CAP: usize> InputSignal<S> for Sum<S, K, CAP> {
    fn value(&self, t: S) -> S {
        self.terms.iter().fold(S::ZERO, |acc, term| acc + term.value(t))
    }
}
