//! The stream that shows a run in FlightGear: one net_fdm datagram every `1/rate` seconds of
//! simulation time, to FlightGear started with
//! `--native-fdm=socket,in,RATE,,PORT,udp --fdm=null`, paced by the wall clock (so the view
//! moves in real time) or as fast as the run goes.

use super::net_fdm::{encode, Fdm};
use crate::sim::Sink;
use crate::site::{lat_lon, Site};
use dasmat_core::frames::EulerAngles;
use dasmat_core::math::Vec3;
use dasmat_core::outputs::{Outputs, SignalId as Id};
use std::net::UdpSocket;
use std::time::{Duration, Instant};

/// Which controls drive which surfaces: index and the deflection that shows as full (±1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Surfaces {
    /// Elevator.
    pub elevator: Option<(usize, f64)>,
    /// Ailerons (the left one; the right shows the opposite).
    pub aileron: Option<(usize, f64)>,
    /// Rudder.
    pub rudder: Option<(usize, f64)>,
    /// Flaps (0..1).
    pub flaps: Option<(usize, f64)>,
    /// Engine speed (RPM).
    pub rpm: Option<usize>,
    /// Manifold pressure (inHg).
    pub mp: Option<usize>,
}

/// Sends a run to FlightGear.
pub struct FlightGearSink {
    sock: UdpSocket,
    version: u32,
    site: Site,
    surfaces: Surfaces,
    realtime: bool,
    epoch: Option<(Instant, f64)>,
    /// Datagrams sent.
    pub sent: u64,
}

impl FlightGearSink {
    /// Sends to `peer` (host:port), net_fdm `version` (24 or 25).
    pub fn new(peer: &str, version: u32, site: Site, surfaces: Surfaces, realtime: bool) -> Result<Self, String> {
        super::net_fdm::size(version).ok_or(format!(
            "flightgear: version must be 24 (JSBSim, older FlightGear) or 25 (FlightGear 2020.3 and later), got {version}"
        ))?;
        let sock = UdpSocket::bind("0.0.0.0:0").map_err(|e| format!("flightgear: cannot open a UDP socket: {e}"))?;
        sock.connect(peer)
            .map_err(|e| format!("flightgear: bad address {peer}: {e} (use host:port, e.g. 127.0.0.1:5502)"))?;
        Ok(Self {
            sock,
            version,
            site,
            surfaces,
            realtime,
            epoch: None,
            sent: 0,
        })
    }

    /// The packet contents for these outputs and controls.
    pub fn fdm(&self, o: &Outputs<f64>, u: &[f64]) -> Fdm {
        let g = |id: Id| o.get(id);
        let (lat, lon) = lat_lon(&self.site, g(Id::Xe), g(Id::Ye), g(Id::H));
        let e = EulerAngles {
            psi: g(Id::Psi),
            theta: g(Id::Theta),
            phi: g(Id::Phi),
        };
        let v_ned = [g(Id::XeDot), g(Id::YeDot), -g(Id::HDot)];
        let vb = e.dcm_earth_to_body().mul_vec(Vec3 {
            x: v_ned[0],
            y: v_ned[1],
            z: v_ned[2],
        });
        let norm = |s: Option<(usize, f64)>| {
            s.and_then(|(i, full)| u.get(i).map(|v| (v / full).clamp(-1.0, 1.0) as f32))
                .unwrap_or(0.0)
        };
        let aileron = norm(self.surfaces.aileron);
        let flaps = norm(self.surfaces.flaps).max(0.0);
        let (fy, fz) = (g(Id::FyS), g(Id::FzS));
        let mut f = Fdm {
            lon,
            lat,
            alt: g(Id::H),
            agl: g(Id::H) as f32,
            phi: e.phi as f32,
            theta: e.theta as f32,
            psi: e.psi as f32,
            alpha: g(Id::Alpha) as f32,
            beta: g(Id::Beta) as f32,
            euler_rates: [g(Id::PhiDot), g(Id::ThetaDot), g(Id::PsiDot)].map(|v| v as f32),
            vcas: g(Id::Vias) as f32,
            climb_rate: g(Id::HDot) as f32,
            v_ned: v_ned.map(|v| v as f32),
            v_body: [vb.x, vb.y, vb.z].map(|v| v as f32),
            a_pilot: [g(Id::FxS), fy, fz].map(|v| v as f32),
            // The ball sits where the apparent gravity points: atan(ay / −az).
            slip_deg: fy.atan2(-fz).to_degrees() as f32,
            num_engines: 1,
            num_wheels: 3,
            gear_pos: [1.0; 3],
            cur_time: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs() as u32)
                .unwrap_or(0),
            visibility: 20_000.0,
            surfaces: [
                norm(self.surfaces.elevator),
                0.0,
                flaps,
                flaps,
                aileron,
                -aileron,
                norm(self.surfaces.rudder),
                0.0,
                0.0,
                0.0,
            ],
            ..Default::default()
        };
        f.eng_state[0] = 2;
        if let Some(v) = self.surfaces.rpm.and_then(|i| u.get(i)) {
            f.rpm[0] = *v as f32;
        }
        if let Some(v) = self.surfaces.mp.and_then(|i| u.get(i)) {
            f.mp[0] = *v as f32;
        }
        f
    }
}

impl Sink for FlightGearSink {
    fn sample(&mut self, t: f64, o: &Outputs<f64>, u: &[f64]) -> Result<(), String> {
        if self.realtime {
            let (t0, s0) = *self.epoch.get_or_insert((Instant::now(), t));
            let due = t0 + Duration::from_secs_f64((t - s0).max(0.0));
            let now = Instant::now();
            if due > now {
                std::thread::sleep(due - now);
            }
        }
        let packet = encode(&self.fdm(o, u), self.version)?;
        match self.sock.send(&packet) {
            Ok(_) => {}
            // Nothing listening (yet): FlightGear takes the latest datagram anyway.
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => {}
            Err(e) => return Err(format!("flightgear: send failed: {e}")),
        }
        self.sent += 1;
        Ok(())
    }
}
