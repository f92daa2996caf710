//! The flight computer in the same process: a [`Transport`] whose far end is the core's
//! [`FcSession`] (the logic the firmware and `dasmat fc-sil` run), fed the wire bytes and
//! answering with wire bytes. Every frame goes through the real protocol (encoding, CRC,
//! commands, status), without a socket: for scripts and tests that need no second process.

use super::transport::Transport;
use dasmat_core::fc::{FcSession, Gains, Reply};
use dasmat_core::link::MAX_WIRE;
use std::collections::VecDeque;
use std::io;
use std::time::Duration;

/// An in-process flight computer.
pub struct Internal {
    fc: FcSession,
    replies: VecDeque<Vec<u8>>,
    stopped: bool,
}

impl Internal {
    /// A flight computer running every `period` s with the default gains.
    pub fn new(period: f64) -> Self {
        Self {
            fc: FcSession::new(0x1D_5E55, period as f32, Gains::default()),
            replies: VecDeque::new(),
            stopped: false,
        }
    }
}

impl Transport for Internal {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        if self.stopped {
            return Err(io::Error::new(io::ErrorKind::BrokenPipe, "the flight computer stopped"));
        }
        let mut frames = vec![];
        self.fc.decoder.feed(bytes, |h, m| frames.push((h, m)));
        for (h, m) in frames {
            let mut out = [0u8; MAX_WIRE];
            match self.fc.on_message(&h, &m, &mut out) {
                Reply::None => {}
                Reply::Send(n) => self.replies.push_back(out[..n.min(MAX_WIRE)].to_vec()),
                Reply::SendAndStop(n) => {
                    self.replies.push_back(out[..n.min(MAX_WIRE)].to_vec());
                    self.stopped = true;
                }
            }
        }
        Ok(())
    }

    fn recv(&mut self, buf: &mut [u8], _timeout: Duration) -> io::Result<Option<usize>> {
        match self.replies.pop_front() {
            Some(r) => {
                let n = r.len().min(buf.len());
                buf[..n].copy_from_slice(&r[..n]);
                Ok(Some(n))
            }
            None if self.stopped => Err(io::Error::new(io::ErrorKind::BrokenPipe, "the flight computer stopped")),
            None => Ok(None),
        }
    }

    fn datagrams(&self) -> bool {
        true
    }
}
