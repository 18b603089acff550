//! A robot's controller set-up: what its local CONAR controller is built from, and the
//! controller panel's edits of it (applied at once to the running controller where they can be).

use conar::{Bounded, Conar, ConarParams, OutputSwitches, Variant};
use std::path::PathBuf;

/// A robot's controller set-up, used when the simulation is (re)built.
pub struct RobotConfig {
    /// The controller's parameters.
    pub params: ConarParams,
    /// The controller's seed.
    pub seed: u64,
    /// Which of the controller's outputs drive the robot.
    pub switches: OutputSwitches,
    /// A loaded controller state, used instead of a fresh controller.
    pub loaded: Option<Conar>,
    /// The parameter editor's draft (a JSON tree of `ConarParams`).
    pub draft: serde_json::Value,
    /// What the last edit came to, for the panel.
    pub message: Option<Result<String, String>>,
    /// The state file box: where Save state writes and Load state reads.
    pub state_path: String,
}

fn as_draft(params: &ConarParams) -> serde_json::Value {
    serde_json::to_value(params).expect("parameters serialise")
}

impl RobotConfig {
    /// The set-up of `variant` with its parameters' defaults and `seed`.
    pub fn new(variant: Variant, seed: u64) -> Self {
        let params = ConarParams::for_variant(variant);
        Self {
            draft: as_draft(&params),
            params,
            seed,
            switches: OutputSwitches::default(),
            loaded: None,
            message: None,
            state_path: format!("controller-{seed}.json"),
        }
    }

    /// Robot `robot`'s controller as this set-up says (the loaded state or a new network), for
    /// robots with `rays` rays.
    pub fn controller(&self, robot: usize, rays: usize) -> Result<Conar, String> {
        let mut c = match &self.loaded {
            Some(c) => c.clone(),
            None => Conar::new(self.params.clone(), self.seed)
                .map_err(|e| format!("robot {robot}: {e}"))?,
        };
        if c.params().sensors != rays {
            return Err(format!(
                "robot {robot}: the controller reads {} sensors but the robots have {rays} rays",
                c.params().sensors
            ));
        }
        c.set_switches(self.switches);
        Ok(c)
    }

    /// Another variant's parameters, tried at once on `live` (a network of another shape takes
    /// them on Reset).
    pub fn choose_variant(&mut self, v: Variant, live: Option<&mut Conar>) {
        let p = ConarParams::for_variant(v);
        self.draft = as_draft(&p);
        // The message, if any, was about the parameters this choice replaces.
        self.message = live.map(|c| match c.set_params(p.clone()) {
            Ok(()) => Ok(format!("variant {v} applied")),
            Err(e) => Err(format!("{e}; the new variant takes effect on Reset")),
        });
        self.params = p;
        self.loaded = None;
    }

    /// The output switches, applied at once to `live`.
    pub fn set_switches(&mut self, s: OutputSwitches, live: Option<&mut Conar>) {
        self.switches = s;
        if let Some(c) = live {
            c.set_switches(s);
        }
    }

    fn state_file(&self) -> PathBuf {
        PathBuf::from(self.state_path.trim())
    }

    /// Writes `live` to the state file.
    pub fn save_state(&mut self, live: &Conar) {
        let path = self.state_file();
        self.message = Some(
            live.save(&path)
                .map(|()| format!("saved {}", path.display()))
                .map_err(|e| e.to_string()),
        );
    }

    /// Reads the state file: it replaces `live` if the network reads as many sensors, and is
    /// used at the next start.
    pub fn load_state(&mut self, live: Option<&mut Conar>) {
        let path = self.state_file();
        let c = match Conar::load(&path) {
            Ok(c) => c,
            Err(e) => {
                self.message = Some(Err(e.to_string()));
                return;
            }
        };
        self.params = c.params().clone();
        self.draft = as_draft(c.params());
        self.switches = c.switches();
        self.message = Some(match live {
            Some(l) if l.params().sensors == c.params().sensors => {
                *l = c.clone();
                Ok(format!("loaded {} into the running robot", path.display()))
            }
            Some(_) => Err("the state has another number of sensors".into()),
            None => Ok(format!("loaded {}; used on Start", path.display())),
        });
        self.loaded = Some(c);
    }

    /// The draft back to the parameters in use (`live`'s, while running); what was said about
    /// the draft (a refusal) goes with it.
    pub fn revert_draft(&mut self, live: Option<&Conar>) {
        let p = live.map_or(&self.params, Conar::params);
        self.draft = as_draft(p);
        self.message = None;
    }

    /// Which parameters apply: those of `live`, the running controller, or else those the next
    /// Start builds a controller from.
    pub fn parameters_in_use(&self, live: Option<&Conar>) -> String {
        let (when, p) = match live {
            Some(c) => ("Running controller", c.params()),
            None => ("At the next Start", &self.params),
        };
        let what = if live.is_none() && self.loaded.is_some() {
            format!("the loaded state {}", self.state_path.trim())
        } else if *p == ConarParams::for_variant(p.variant) {
            format!("defaults of variant {}", p.variant)
        } else {
            format!("edited parameters (from variant {})", p.variant)
        };
        format!("{when}: {what}.")
    }

    /// Whether the draft differs from the parameters in use (`live`'s, or the next Start's).
    pub fn draft_pending(&self, live: Option<&Conar>) -> bool {
        self.draft != as_draft(live.map_or(&self.params, Conar::params))
    }

    /// The draft's values outside their documented bounds (none if the draft does not parse).
    pub fn draft_out_of_bounds(&self) -> Vec<Bounded> {
        serde_json::from_value::<ConarParams>(self.draft.clone())
            .map(|p| p.out_of_bounds())
            .unwrap_or_default()
    }

    /// Applies the parameter draft: validated and within its documented bounds, then
    /// `Conar::set_params` between iterations.
    pub fn apply_draft(&mut self, live: Option<&mut Conar>) -> Result<String, String> {
        let p: ConarParams =
            serde_json::from_value(self.draft.clone()).map_err(|e| e.to_string())?;
        p.validate()?;
        let outside: Vec<String> = p.out_of_bounds().iter().map(|b| b.to_string()).collect();
        if !outside.is_empty() {
            return Err(format!("refused: {}", outside.join("; ")));
        }
        if let Some(c) = live {
            c.set_params(p.clone()).map_err(|e| e.to_string())?;
            self.params = p;
            Ok("applied to the running controller".into())
        } else {
            self.params = p;
            self.loaded = None;
            Ok("parameters set: used at the next Start".into())
        }
    }
}
