//! Radio navigation after FDC's NAVLIB: ground stations as data ([`stations`]), the ILS
//! localizer and glideslope ([`mod@ils`]), VOR ([`mod@vor`]) and DME ([`mod@dme`]) as an aircraft's
//! receivers see them, with their coverage limits and validity flags, seeded beam bends, and
//! seeded receiver noise ([`mod@noise`]).
//!
//! Positions are flat-Earth (north, east, elevation above sea level, m), the frame of the
//! states `xe`, `ye`, `H`; a host that knows the site's latitude and longitude converts a
//! station's WGS-84 position into it. Angles in radians; headings and courses true, except the
//! VOR's radials, which are magnetic through the station's declination.
//!
//! Sources of the numbers (ICAO Annex 10, Volume I, *Radio Navigation Aids*, 6th ed. 2006):
//! localizer 3.1.3 (coverage 3.1.3.3, displacement sensitivity 3.1.3.7, course bends
//! 3.1.3.4), glide path 3.1.5 (coverage 3.1.5.3, sensitivity 3.1.5.6, bends 3.1.5.4), VOR 3.3,
//! DME 3.5; the receiver's 150 µA full scale from ARINC 578/710 (ILS receivers). The choices
//! made where the standard leaves room are listed in each module.

pub mod dme;
pub mod ils;
pub mod noise;
pub mod stations;
pub mod vor;

pub use dme::{dme, DmeReading};
pub use ils::{ils, Bends, IlsReading};
pub use noise::ReceiverNoise;
pub use stations::{Dme, NavError, Runway, Vor};
pub use vor::{vor, ToFrom, VorReading};

use crate::math::Vec3;
use crate::Scalar;

/// Most runways (ILS), VOR stations and DME stations a [`NavAids`] holds.
pub const MAX_STATIONS: usize = 4;

/// The ground stations a simulation knows, several of each kind, and which of them the
/// aircraft's receivers are tuned to (the catalogue's navigation outputs read the tuned ones).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavAids<S> {
    /// Runways with their ILS.
    pub runways: [Option<Runway<S>>; MAX_STATIONS],
    /// VOR stations.
    pub vors: [Option<Vor<S>>; MAX_STATIONS],
    /// DME stations.
    pub dmes: [Option<Dme<S>>; MAX_STATIONS],
    /// The runway whose ILS the receiver is tuned to (`None`: nothing tuned, flags down).
    pub tuned_ils: Option<usize>,
    /// The VOR the receiver is tuned to.
    pub tuned_vor: Option<usize>,
    /// The DME the interrogator is tuned to.
    pub tuned_dme: Option<usize>,
    /// The course selected on the VOR receiver (OBS, magnetic, rad): the VOR deviation and the
    /// TO/FROM flag are relative to it.
    pub vor_course: S,
    /// Beam bends of the tuned ILS (none by default).
    pub bends: Bends<S>,
}

impl<S: Scalar> Default for NavAids<S> {
    /// The project's historical runway, tuned: threshold at the origin heading north, 3° glide
    /// path, localizer 2 km ahead of the threshold, glideslope antenna 300 m past it, a DME at
    /// the glideslope antenna; no VOR.
    fn default() -> Self {
        let rw = Runway::<S>::historical();
        let mut n = Self::empty();
        n.dmes[0] = Some(Dme {
            position: rw.glideslope,
            range: S::c(dme::DEFAULT_RANGE_M),
        });
        n.runways[0] = Some(rw);
        n.tuned_ils = Some(0);
        n.tuned_dme = Some(0);
        n
    }
}

impl<S: Scalar> NavAids<S> {
    /// No station at all, nothing tuned.
    pub fn empty() -> Self {
        Self {
            runways: [None; MAX_STATIONS],
            vors: [None; MAX_STATIONS],
            dmes: [None; MAX_STATIONS],
            tuned_ils: None,
            tuned_vor: None,
            tuned_dme: None,
            vor_course: S::ZERO,
            bends: Bends::none(),
        }
    }

    /// The tuned runway, if any.
    pub fn runway(&self) -> Option<&Runway<S>> {
        self.tuned_ils
            .and_then(|i| self.runways.get(i))
            .and_then(|r| r.as_ref())
    }

    /// The tuned VOR, if any.
    pub fn vor(&self) -> Option<&Vor<S>> {
        self.tuned_vor.and_then(|i| self.vors.get(i)).and_then(|r| r.as_ref())
    }

    /// The tuned DME, if any.
    pub fn dme(&self) -> Option<&Dme<S>> {
        self.tuned_dme.and_then(|i| self.dmes.get(i)).and_then(|r| r.as_ref())
    }

    /// Every receiver's reading at position `pos` (north, east, altitude, m).
    pub fn receive(&self, pos: Vec3<S>) -> Readings<S> {
        Readings {
            ils: match self.runway() {
                Some(rw) => ils(rw, pos, &self.bends),
                None => IlsReading::invalid(),
            },
            vor: match self.vor() {
                Some(v) => vor(v, pos, self.vor_course),
                None => VorReading::invalid(),
            },
            dme: match self.dme() {
                Some(d) => dme(d, pos),
                None => DmeReading::invalid(),
            },
        }
    }
}

/// What the tuned receivers read at one position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Readings<S> {
    /// ILS (localizer and glideslope).
    pub ils: IlsReading<S>,
    /// VOR.
    pub vor: VorReading<S>,
    /// DME.
    pub dme: DmeReading<S>,
}

/// Wraps an angle to (−π, π].
pub(crate) fn wrap_pi<S: Scalar>(a: S) -> S {
    let tau = S::c(2.0) * S::PI;
    let x = a - tau * ((a + S::PI) / tau).floor();
    // floor puts x in [−π, π); move −π to π.
    if x <= -S::PI {
        x + tau
    } else {
        x
    }
}

/// Wraps an angle to [0, 2π).
pub(crate) fn wrap_2pi<S: Scalar>(a: S) -> S {
    let tau = S::c(2.0) * S::PI;
    let x = a - tau * (a / tau).floor();
    if x >= tau {
        S::ZERO
    } else {
        x
    }
}
