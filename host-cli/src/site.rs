//! Where the simulated aircraft is on the earth: the geodetic position of the flat-earth origin
//! (xe = ye = 0) and the magnetic field there, for the outputs that speak latitude and
//! longitude (GNSS, MAVLink, FlightGear).

/// Where the simulated aircraft is on the earth, and the earth's magnetic field there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// Latitude of xe = ye = 0 (rad).
    pub lat: f64,
    /// Longitude of xe = ye = 0 (rad).
    pub lon: f64,
    /// Magnetic field north, east, down (gauss).
    pub mag_ned: [f64; 3],
}

impl Default for Site {
    /// Delft (52.0° N, 4.37° E), a field of 0.49 gauss at 67° inclination, no declination.
    fn default() -> Self {
        Self {
            lat: 52.0f64.to_radians(),
            lon: 4.37f64.to_radians(),
            mag_ned: [0.19, 0.0, 0.45],
        }
    }
}

/// WGS-84 semi-major axis (m) and first eccentricity squared.
const A_WGS84: f64 = 6_378_137.0;
const E2_WGS84: f64 = 6.694_379_990_14e-3;

/// Latitude and longitude (rad) of the point xe north and ye east of the site at height h:
/// dφ = xe/(M + h), dλ = ye/((N + h) cos φ0), with the meridian radius M = a(1−e²)/(1−e²sin²φ)^1.5
/// and the prime-vertical radius N = a/√(1−e²sin²φ) (a local flat earth, exact to first order).
pub fn lat_lon(site: &Site, xe: f64, ye: f64, h: f64) -> (f64, f64) {
    let s2 = site.lat.sin().powi(2);
    let w = (1.0 - E2_WGS84 * s2).sqrt();
    let m = A_WGS84 * (1.0 - E2_WGS84) / (w * w * w);
    let n = A_WGS84 / w;
    (site.lat + xe / (m + h), site.lon + ye / ((n + h) * site.lat.cos()))
}

/// The flat-earth position (xe north, ye east, m) of latitude `lat` and longitude `lon` (rad)
/// at height h: the inverse of [`lat_lon`], with the same radii of the site.
pub fn flat_position(site: &Site, lat: f64, lon: f64, h: f64) -> (f64, f64) {
    let s2 = site.lat.sin().powi(2);
    let w = (1.0 - E2_WGS84 * s2).sqrt();
    let m = A_WGS84 * (1.0 - E2_WGS84) / (w * w * w);
    let n = A_WGS84 / w;
    ((lat - site.lat) * (m + h), (lon - site.lon) * (n + h) * site.lat.cos())
}
