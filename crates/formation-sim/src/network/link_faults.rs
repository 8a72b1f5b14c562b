//! The link faults of `[[faults]]` as the network draws them, message by message: a silent
//! drone's out-links and a cut link carry nothing in their window; Gilbert-Elliott bursts
//! and per-link loss drop messages from their own streams (`fault_streams::link_rng`),
//! on top of, and without touching, the `[network]` loss draws.

use crate::fault_streams::link_rng;
use crate::fault_window::Window;
use crate::rng::Rng;
use crate::scenario::fault_config::{DropoutMode, FaultConfig};

/// How a link fault decides a message's fate.
#[derive(Clone, Debug)]
enum Process {
    /// every message in the window is dropped
    Blocked,
    /// Gilbert-Elliott: a good and a bad state, each with its loss probability; per message
    /// the state moves first (`enter_bad`, `leave_bad`), then the loss is drawn
    Bursts { enter_bad: f64, leave_bad: f64, loss_bad: f64, loss_good: f64, bad: bool, rng: Rng },
}

/// One fault on one link.
#[derive(Clone, Debug)]
pub(crate) struct LinkFault {
    /// index in `[[faults]]`
    fault: usize,
    window: Window,
    process: Process,
    /// messages it dropped
    dropped: u64,
}

impl LinkFault {
    /// Whether the message broadcast at `t` is dropped by this fault (each in-window message
    /// makes the same draws whatever befalls it otherwise).
    pub(crate) fn drops(&mut self, t: f64) -> bool {
        if !self.window.contains(t) {
            return false;
        }
        let dropped = match &mut self.process {
            Process::Blocked => true,
            Process::Bursts { enter_bad, leave_bad, loss_bad, loss_good, bad, rng } => {
                let switch = rng.bernoulli(if *bad { *leave_bad } else { *enter_bad });
                *bad ^= switch;
                rng.bernoulli(if *bad { *loss_bad } else { *loss_good })
            }
        };
        self.dropped += u64::from(dropped);
        dropped
    }
}

/// Every link fault, per link in the network's link order.
#[derive(Clone, Debug, Default)]
pub struct LinkFaults {
    pub(crate) per_link: Vec<Vec<LinkFault>>,
}

impl LinkFaults {
    /// The link faults among `faults` on `links` (`(sender, receiver)` in the network's
    /// order) for the run seeded by `seed`; empty when there is none.
    pub fn new(faults: &[FaultConfig], links: &[(usize, usize)], seed: u64) -> Self {
        let mut per_link: Vec<Vec<LinkFault>> = vec![Vec::new(); links.len()];
        let mut any = false;
        for (index, f) in faults.iter().enumerate() {
            let Some(window) = f.window().map(Window::new) else { continue };
            for (k, &(from, to)) in links.iter().enumerate() {
                if let Some(process) = process_of(f, from, to, seed, index) {
                    per_link[k].push(LinkFault { fault: index, window, process, dropped: 0 });
                    any = true;
                }
            }
        }
        if !any {
            per_link.clear();
        }
        Self { per_link }
    }

    /// True when no link has a fault.
    pub fn is_empty(&self) -> bool {
        self.per_link.is_empty()
    }

    /// Messages fault `fault` dropped so far, over every link.
    pub fn dropped(&self, fault: usize) -> u64 {
        self.per_link.iter().flatten().filter(|l| l.fault == fault).map(|l| l.dropped).sum()
    }
}

/// The process fault `f` (entry `index`) runs on the link `from -> to`, if it acts on it.
fn process_of(f: &FaultConfig, from: usize, to: usize, seed: u64, index: usize) -> Option<Process> {
    let listed = |links: &Option<Vec<[usize; 2]>>| links.as_ref().is_none_or(|l| l.contains(&[from, to]));
    match f {
        FaultConfig::Dropout { agent, mode: DropoutMode::Silent, .. } => (*agent == from).then_some(Process::Blocked),
        FaultConfig::LinkCut { link, both_directions, .. } => {
            let cut = *link == [from, to] || (*both_directions && *link == [to, from]);
            cut.then_some(Process::Blocked)
        }
        FaultConfig::BurstLoss { links, enter_bad, leave_bad, loss_bad, loss_good, .. } => {
            listed(links).then(|| Process::Bursts {
                enter_bad: *enter_bad,
                leave_bad: *leave_bad,
                loss_bad: *loss_bad,
                loss_good: *loss_good,
                bad: false,
                rng: link_rng(seed, index, from, to),
            })
        }
        FaultConfig::LinkLoss { links, probability, .. } => listed(links).then(|| Process::Bursts {
            enter_bad: 0.0,
            leave_bad: 0.0,
            loss_bad: *probability,
            loss_good: *probability,
            bad: false,
            rng: link_rng(seed, index, from, to),
        }),
        _ => None,
    }
}
