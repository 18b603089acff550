//! `sinar connect ADDR [--variant full] [--params FILE] [--load STATE] [--save STATE | --save-dir
//! DIR] [--seed S]`: a CONAR controller process driving one robot of a `sinar serve` run
//! (appendix B.3). It writes only where its user says: the server's `save` requests go to
//! `--save`, or into `--save-dir`, and are refused without either.

use anyhow::{Context, Result, ensure};
use conar::{Conar, ConarParams, Variant};
use sensorimotor::{Command, Controller, SensorFrame};
use sinar_net::client::{Client, ClientConfig, NetController, SaveTarget};
use sinar_net::{Counters, Encoding, stderr_logger};
use std::path::{Path, PathBuf};
use std::time::Duration;

#[derive(clap::Args)]
pub struct Args {
    /// The server's address, e.g. 127.0.0.1:7878.
    pub addr: String,
    /// Controller variant: original (ch. 3), punishment (ch. 4) or full (ch. 5).
    #[arg(long, default_value = "full")]
    pub variant: Variant,
    /// Parameter file (TOML, see docs/model.md) instead of the variant's defaults.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Start from a saved controller state (controller.json) instead of a new network.
    #[arg(long)]
    pub load: Option<PathBuf>,
    /// Save the controller's state here when the session ends, and when the server asks.
    #[arg(long, conflicts_with = "save_dir")]
    pub save: Option<PathBuf>,
    /// When the server asks for the state to be saved, save it in this directory, under the
    /// file name the server gives (its last component only). Without this or --save, the
    /// server's requests are refused.
    #[arg(long)]
    pub save_dir: Option<PathBuf>,
    /// Controller seed (default: the one the server suggests, which reproduces `sinar run`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Wire encoding to ask for after the handshake.
    #[arg(long, default_value = "json")]
    pub encoding: Encoding,
    /// Give up when the server says nothing for this long, milliseconds (0: wait for ever).
    #[arg(long, default_value_t = 600_000)]
    pub idle_timeout_ms: u64,
    /// Only errors on stderr.
    #[arg(short, long)]
    pub quiet: bool,
}

/// CONAR as a network controller: it can save its state and report its diagnostics.
struct RemoteConar(Conar);

impl Controller for RemoteConar {
    fn step(&mut self, frame: &SensorFrame) -> Command {
        self.0.step(frame)
    }
}

impl NetController for RemoteConar {
    fn save_state(&mut self, path: &Path) -> Result<(), String> {
        self.0.save(path).map_err(|e| e.to_string())
    }

    fn counters(&self) -> Counters {
        match serde_json::to_value(self.0.diagnostics()) {
            Ok(serde_json::Value::Object(mut map)) => {
                map.insert("steps".into(), self.0.steps().into());
                map
            }
            _ => Counters::new(),
        }
    }
}

pub fn run(args: Args) -> Result<()> {
    let params = match &args.params {
        Some(path) => Some(ConarParams::load(path)?),
        None => None,
    };
    let config = ClientConfig {
        name: format!(
            "sinar connect {} ({})",
            env!("CARGO_PKG_VERSION"),
            args.variant
        ),
        encoding: args.encoding,
        idle_timeout: (args.idle_timeout_ms > 0)
            .then(|| Duration::from_millis(args.idle_timeout_ms)),
        saves: match (&args.save, &args.save_dir) {
            (Some(file), _) => SaveTarget::File(file.clone()),
            (None, Some(dir)) => SaveTarget::Directory(dir.clone()),
            (None, None) => SaveTarget::Refuse,
        },
        log: stderr_logger("sinar connect: "),
        ..ClientConfig::default()
    };
    if let Some(dir) = &args.save_dir {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let mut client = Client::connect(args.addr.as_str(), &config)
        .with_context(|| format!("connecting to {}", args.addr))?;
    let welcome = client.welcome().clone();
    let seed = args.seed.unwrap_or(welcome.seed);
    let conar = match &args.load {
        Some(path) => {
            let mut conar =
                Conar::load(path).with_context(|| format!("loading {}", path.display()))?;
            if let Some(p) = params {
                conar
                    .set_params(p)
                    .context("applying --params to the loaded state")?;
            }
            conar
        }
        None => Conar::new(
            params.unwrap_or_else(|| ConarParams::for_variant(args.variant)),
            seed,
        )?,
    };
    ensure!(
        conar.params().sensors == welcome.sensors,
        "the controller reads {} sensors but the server's robot has {}",
        conar.params().sensors,
        welcome.sensors
    );
    if !args.quiet {
        eprintln!(
            "sinar connect: robot {} of {} at {} ({} sensors, {} encoding, seed {seed})",
            welcome.robot, welcome.robots, args.addr, welcome.sensors, welcome.encoding
        );
    }
    let mut brain = RemoteConar(conar);
    let session = client.run(&mut brain);
    // The state is valid whatever ended the session, so --save happens either way.
    if let Some(path) = &args.save {
        brain
            .0
            .save(path)
            .with_context(|| format!("saving the controller to {}", path.display()))?;
    }
    match session {
        Ok(session) => {
            if !args.quiet {
                eprintln!(
                    "sinar connect: {} frames answered; server: {}",
                    session.frames, session.reason
                );
            }
            Ok(())
        }
        Err(e) => Err(anyhow::Error::new(e).context(format!(
            "driving robot {} of the run at {}",
            welcome.robot, args.addr
        ))),
    }
}
