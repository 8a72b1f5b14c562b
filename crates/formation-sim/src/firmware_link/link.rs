//! The byte pipe to the image: QEMU's `netduinoplus2` with USART1 on its standard input
//! and output, or the image's frame server in-process.

use std::io::{Read, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::Duration;

use formation_wire::{Deframer, Kind, MAX_FRAME, Server};

use crate::{ConfigError, SimError};

/// The QEMU system emulator of 32-bit Arm.
pub const QEMU: &str = "qemu-system-arm";
/// How long a reply may take before the image is declared lost (QEMU boots in well under this).
const REPLY_TIMEOUT: Duration = Duration::from_secs(20);

/// Why the firmware run could not be set up or went on.
#[derive(Debug, thiserror::Error)]
pub enum FirmwareError {
    /// QEMU or the image could not be started
    #[error("cannot start `{QEMU}` with {image}: {reason}")]
    Start {
        /// the image
        image: String,
        /// why
        reason: String,
    },
    /// the image did not answer as the wire format says
    #[error("firmware link: {0}")]
    Link(String),
    /// a scenario the image does not serve
    #[error("--firmware cannot run {0}")]
    Unsupported(String),
    /// an unknown `--firmware` value
    #[error("--firmware {0}: expected `qemu` or `host-f32`")]
    Option(String),
    /// the scenario's own error
    #[error(transparent)]
    Sim(#[from] SimError),
}

impl From<ConfigError> for FirmwareError {
    fn from(e: ConfigError) -> Self {
        Self::Sim(SimError::Config(e))
    }
}

/// A running QEMU: its standard input, and the frames a reader thread found in its output.
pub struct Qemu {
    child: Child,
    stdin: ChildStdin,
    frames: Receiver<(u8, Vec<u8>)>,
    /// the `Boot` frame's report: the size example's thrust command [N]
    pub self_test: Option<f32>,
}

/// Where the frames go.
pub enum Link {
    /// the image on QEMU
    Qemu(Qemu),
    /// the image's frame server, in this process
    InProcess(Box<Server>, Vec<u8>),
}

impl Link {
    /// Boots `image` on QEMU and waits for its `Boot` frame.
    pub fn qemu(image: &Path) -> Result<Self, FirmwareError> {
        let start = |reason: String| FirmwareError::Start { image: image.display().to_string(), reason };
        if !image.is_file() {
            return Err(start("no such image (cargo build -p formation-firmware-example --target thumbv7em-none-eabihf --release, or set FORMATION_FIRMWARE_IMAGE)".into()));
        }
        let mut child = Command::new(QEMU)
            .args(["-M", "netduinoplus2", "-display", "none", "-monitor", "none", "-serial", "stdio", "-kernel"])
            .arg(image)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| start(e.to_string()))?;
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            return Err(start("no pipes".into()));
        };
        let (tx, frames) = channel();
        std::thread::spawn(move || {
            let mut d = Deframer::new();
            for byte in std::io::BufReader::new(stdout).bytes() {
                let Ok(b) = byte else { break };
                if d.push(b) {
                    let (kind, payload) = d.frame();
                    if tx.send((kind, payload.to_vec())).is_err() {
                        break;
                    }
                }
            }
        });
        let mut q = Qemu { child, stdin, frames, self_test: None };
        match q.next()? {
            (k, p) if k == Kind::Boot as u8 => {
                q.self_test = p.try_into().ok().map(|b| f32::from_bits(u32::from_le_bytes(b)));
                Ok(Self::Qemu(q))
            }
            (k, p) => Err(FirmwareError::Link(unexpected(k, &p))),
        }
    }

    /// The frame server in-process.
    pub fn in_process() -> Self {
        Self::InProcess(Box::new(Server::new()), vec![0; MAX_FRAME])
    }

    /// Sends one frame and returns the reply's kind and payload.
    pub fn exchange(&mut self, frame: &[u8]) -> Result<(u8, Vec<u8>), FirmwareError> {
        match self {
            Self::Qemu(q) => {
                q.stdin
                    .write_all(frame)
                    .and_then(|()| q.stdin.flush())
                    .map_err(|e| FirmwareError::Link(e.to_string()))?;
                q.next()
            }
            Self::InProcess(server, out) => {
                let mut d = Deframer::new();
                let complete = frame.iter().any(|&b| d.push(b));
                if !complete {
                    return Err(FirmwareError::Link("a frame that does not decode".into()));
                }
                let (kind, payload) = d.frame();
                let n = server.handle(kind, payload, out);
                let mut back = Deframer::new();
                out.iter().take(n).for_each(|&b| {
                    back.push(b);
                });
                let (kind, payload) = back.frame();
                Ok((kind, payload.to_vec()))
            }
        }
    }
}

impl Qemu {
    /// The next frame from the image; a `Fault` frame or silence is an error.
    fn next(&mut self) -> Result<(u8, Vec<u8>), FirmwareError> {
        match self.frames.recv_timeout(REPLY_TIMEOUT) {
            Ok((k, p)) if k == Kind::Fault as u8 => Err(FirmwareError::Link(unexpected(k, &p))),
            Ok(frame) => Ok(frame),
            Err(RecvTimeoutError::Timeout) => Err(FirmwareError::Link(format!("no reply in {REPLY_TIMEOUT:?}"))),
            Err(RecvTimeoutError::Disconnected) => Err(FirmwareError::Link("QEMU exited".into())),
        }
    }
}

impl Drop for Qemu {
    fn drop(&mut self) {
        // the image serves for ever: stop the emulator with the run
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// An unexpected frame, described (a fault's exception number and status registers).
pub fn unexpected(kind: u8, payload: &[u8]) -> String {
    let word = |i: usize| payload.get(4 * i..4 * i + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    if kind == Kind::Fault as u8 {
        return format!(
            "the image faulted: exception {:?}, CFSR {:#010x?}, HFSR {:#010x?}",
            word(0),
            word(1).unwrap_or(0),
            word(2).unwrap_or(0)
        );
    }
    format!("unexpected frame of kind {kind:#04x} ({} bytes)", payload.len())
}
