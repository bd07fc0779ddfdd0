//! A run stepped by its caller, one controller sample at a time (a reinforcement-learning
//! environment's `step`): the caller reads the measured signals at a sample, gives the command
//! to hold until the next one, and so on to the end of the scenario.
//!
//! The run is the batch run itself — [`run_external`] on its own thread, its law at the end of a
//! rendezvous channel — so a stepped episode is the same loop, plant, road, grid and metrics as
//! `susp run`, and the integration between samples stays the allocation-free hot loop (the
//! measurement and command buffers go back and forth, none is allocated per sample). Dropping
//! the stepper before the end stops the run (its law sees the channel closed) and joins the
//! thread.

use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use super::external::{ExternalLaw, run_external};
use super::{Error, Hooks};
use crate::SimError;
use crate::metrics::MetricSet;
use crate::plant::MAX_CORNERS;
use crate::scenario::Scenario;
use crate::signal::SignalInfo;

/// From the run to the caller.
enum Event {
    /// The measured signals and the commands, once.
    Begin(Vec<SignalInfo>, Vec<SignalInfo>),
    /// A controller sample: its time, s, and the measured values.
    Sample(f64, Vec<f64>),
    /// The run ended (boxed: a metric set is large, and sent once).
    Done(Box<Result<MetricSet, Error>>),
}

/// The law of the stepped run: each sample goes to the caller, the command comes back.
struct Channel {
    events: SyncSender<Event>,
    commands: Receiver<(Vec<f64>, [f64; MAX_CORNERS])>,
    spare: Option<Vec<f64>>,
}

impl ExternalLaw for Channel {
    fn begin(&mut self, measured: &[SignalInfo], commands: &[SignalInfo]) -> Result<(), SimError> {
        self.spare = Some(vec![0.0; measured.len()]);
        self.events
            .send(Event::Begin(measured.to_vec(), commands.to_vec()))
            .map_err(|_| SimError::Interrupted { time: 0.0 })
    }

    fn update(&mut self, t: f64, measured: &[f64], command: &mut [f64]) -> Result<(), SimError> {
        let stopped = SimError::Interrupted { time: t };
        let mut buf = self.spare.take().ok_or(stopped.clone())?;
        buf.copy_from_slice(measured);
        self.events
            .send(Event::Sample(t, buf))
            .map_err(|_| stopped.clone())?;
        let (buf, u) = self.commands.recv().map_err(|_| stopped)?;
        self.spare = Some(buf);
        command.copy_from_slice(&u[..command.len()]);
        Ok(())
    }
}

/// Where a stepped run is.
#[derive(Debug)]
pub enum Step<'a> {
    /// At a controller sample: time (s) and the measured values, in the order of
    /// [`Stepper::measured`]; the next [`Stepper::step`] gives its command.
    Sample(f64, &'a [f64]),
    /// The run ended: its metrics, or why it stopped.
    Done(&'a Result<MetricSet, Error>),
}

/// A run of a scenario stepped by its caller.
pub struct Stepper {
    commands: Option<SyncSender<(Vec<f64>, [f64; MAX_CORNERS])>>,
    events: Receiver<Event>,
    thread: Option<JoinHandle<()>>,
    measured: Vec<SignalInfo>,
    inputs: Vec<SignalInfo>,
    sample: Option<(f64, Vec<f64>)>,
    done: Option<Result<MetricSet, Error>>,
    command_range: Option<(f64, f64)>,
}

impl Stepper {
    /// Starts `scn` and waits for its first controller sample (t = 0).
    ///
    /// # Errors
    ///
    /// The run's error when it cannot start.
    pub fn start(scn: Scenario) -> Result<Self, Error> {
        let command_range = scn.vehicle.damper.map(|d| d.command_range());
        let (event_tx, events) = sync_channel(0);
        let (command_tx, command_rx) = sync_channel(0);
        let thread = std::thread::Builder::new()
            .name("susp-stepper".into())
            .spawn(move || {
                let mut law = Channel {
                    events: event_tx.clone(),
                    commands: command_rx,
                    spare: None,
                };
                let outcome = run_external(&scn, &mut law, &mut [], &mut Hooks::default());
                // The caller may be gone (a stepper dropped mid-run): nothing to tell.
                let _ = event_tx.send(Event::Done(Box::new(outcome)));
            })
            .map_err(Error::Io)?;
        let mut s = Self {
            commands: Some(command_tx),
            events,
            thread: Some(thread),
            measured: Vec::new(),
            inputs: Vec::new(),
            sample: None,
            done: None,
            command_range,
        };
        if let Some(Event::Begin(measured, inputs)) = s.next_event() {
            (s.measured, s.inputs) = (measured, inputs);
            s.next_sample();
        }
        if matches!(s.done, Some(Err(_))) {
            let e = s.done.take().and_then(Result::err);
            return Err(e.expect("an error outcome"));
        }
        Ok(s)
    }

    /// The next event from the run; None once it has ended (the outcome is in `done`).
    fn next_event(&mut self) -> Option<Event> {
        match self.events.recv() {
            Ok(Event::Done(outcome)) => {
                self.done = Some(*outcome);
                None
            }
            Ok(e) => Some(e),
            // The run's thread ended without a word: only a panic does that.
            Err(_) => {
                let time = self.sample.as_ref().map_or(0.0, |s| s.0);
                let what = "the stepped run's thread panicked";
                self.done = Some(Err(SimError::Controller { time, what }.into()));
                None
            }
        }
    }

    /// Reads the run's next sample (or its outcome).
    fn next_sample(&mut self) {
        if let Some(Event::Sample(t, m)) = self.next_event() {
            self.sample = Some((t, m));
        }
    }

    /// The measured signals, in the order of [`Step::Sample`]'s values (the `/plant` fields).
    pub fn measured(&self) -> &[SignalInfo] {
        &self.measured
    }

    /// The commands [`Stepper::step`] takes, in order (the plant's inputs).
    pub fn inputs(&self) -> &[SignalInfo] {
        &self.inputs
    }

    /// The range (u_min, u_max) of every command on a model with semi-active dampers, in the
    /// commands' unit ([`crate::plant::SemiActiveDamper::command_range`]); None for a force
    /// or valve command, whose limits are the plant's keys.
    pub fn command_range(&self) -> Option<(f64, f64)> {
        self.command_range
    }

    /// Where the run is.
    pub fn state(&self) -> Step<'_> {
        match (&self.done, &self.sample) {
            (Some(done), _) => Step::Done(done),
            (None, Some((t, m))) => Step::Sample(*t, m),
            (None, None) => unreachable!("a started stepper has a sample or an outcome"),
        }
    }

    /// Holds `command` (one value per input, in the inputs' unit) until the next controller
    /// sample and runs to it; at the end of the run, the outcome. A command given after the
    /// end is ignored.
    ///
    /// # Panics
    ///
    /// If `command` does not have one value per input.
    pub fn step(&mut self, command: &[f64]) -> Step<'_> {
        assert_eq!(command.len(), self.inputs.len(), "one command per input");
        if self.done.is_none()
            && let Some((_, buf)) = self.sample.take()
        {
            let mut u = [0.0; MAX_CORNERS];
            u[..command.len()].copy_from_slice(command);
            let sent = self
                .commands
                .as_ref()
                .is_some_and(|c| c.send((buf, u)).is_ok());
            if sent {
                self.next_sample();
            } else {
                self.next_event();
            }
        }
        self.state()
    }
}

impl Drop for Stepper {
    fn drop(&mut self) {
        // Closing the command channel stops a run still waiting for one.
        self.commands = None;
        while self.done.is_none() {
            self.next_event();
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::run;

    const SCN: &str = r#"
name = "steps"
[sim]
duration = 0.5
dt = 1e-3
[vehicle]
model = "quarter-car"
[road]
kind = "iso8608"
class = "C"
speed = 20.0
seed = 3
[controller]
kind = "skyhook"
rate = 200.0
"#;

    /// Stepping sky-hook by hand gives the kind's metrics bit for bit, one step per
    /// controller sample.
    #[test]
    fn stepped_skyhook_equals_the_kind() {
        let scn = Scenario::parse(SCN, None).unwrap();
        let want = run(&scn, &mut [], &mut Hooks::default()).unwrap();
        let mut s = Stepper::start(scn).unwrap();
        let v = s
            .measured()
            .iter()
            .position(|m| m.name == "z_s_dot")
            .unwrap();
        let mut steps = 0;
        let got = loop {
            let u = match s.state() {
                Step::Sample(_, m) => -3000.0 * m[v],
                Step::Done(outcome) => break outcome.as_ref().unwrap().as_slice().to_vec(),
            };
            steps += 1;
            s.step(&[u]);
        };
        assert_eq!(got, want.as_slice());
        assert_eq!(steps, 101);
    }

    /// A stepper dropped mid-run stops its thread.
    #[test]
    fn dropping_mid_run_stops_it() {
        let scn = Scenario::parse(SCN, None).unwrap();
        let mut s = Stepper::start(scn).unwrap();
        s.step(&[0.0]);
        drop(s);
    }
}
