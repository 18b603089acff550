//! The thesis's per-phase metrics, by the names files and `[reference]` tables use.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// One metric of the thesis's tables: what a phase's counts hold, a script's `[reference]`
/// gives and the summaries, comparisons, sweeps and the reproduction report show. A new one is
/// a variant here; the compiler then names every match that must learn it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// Repulsive contacts the contact sensors felt, rear ones included ("No. Collisions").
    Collisions,
    /// Runs of collisions less than the episode gap apart.
    CollisionEpisodes,
    /// Repulsive contacts behind the robot, which no contact sensor feels.
    RearContacts,
    /// Touches of targets ("captures*" in Tables 5.1 and 5.2).
    AttractiveContacts,
    /// Targets removed after enough touches.
    Captures,
    /// Monotonies the controller detected.
    Monotonies,
}

impl Metric {
    /// Every metric, in table order.
    pub const ALL: [Metric; 6] = [
        Metric::Collisions,
        Metric::CollisionEpisodes,
        Metric::RearContacts,
        Metric::AttractiveContacts,
        Metric::Captures,
        Metric::Monotonies,
    ];

    /// The name in files, columns and `[reference]` (`collision_episodes`).
    pub fn name(self) -> &'static str {
        match self {
            Metric::Collisions => "collisions",
            Metric::CollisionEpisodes => "collision_episodes",
            Metric::RearContacts => "rear_contacts",
            Metric::AttractiveContacts => "attractive_contacts",
            Metric::Captures => "captures",
            Metric::Monotonies => "monotonies",
        }
    }

    /// The name as prose and tables print it (`collision episodes`).
    pub fn label(self) -> String {
        self.name().replace('_', " ")
    }
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Metric {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Metric::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown metric `{s}`"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_match_serde() {
        for m in Metric::ALL {
            assert_eq!(m.name().parse::<Metric>(), Ok(m));
            assert_eq!(
                serde_json::to_string(&m).unwrap(),
                format!("\"{}\"", m.name())
            );
        }
        assert_eq!(Metric::CollisionEpisodes.label(), "collision episodes");
        assert!("collision".parse::<Metric>().is_err());
    }
}
