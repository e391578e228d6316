//! What an FMU simulates: a scenario with its `--set`s, or a Modelica model with its class and
//! `--set`s. Written to the FMU's `resources/` by the exporter, read back by the binary at
//! `fmi2Instantiate`; its hash is the FMU's GUID.

use serde::{Deserialize, Serialize};

/// The configuration file in `resources/`.
pub const CONFIG_FILE: &str = "measbot-fmu.json";
/// The Modelica text of a model FMU in `resources/`.
pub const MODEL_FILE: &str = "model.mo";
/// Version of the configuration format (a newer binary refuses an older format by name).
pub const FORMAT: u32 = 1;

/// The model of an FMU.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Config {
    /// A built-in scenario (`measbot-cli scenarios`) with `--set KEY=VALUE` settings, as text.
    Scenario {
        /// Scenario name (`robot-current-step`).
        scenario: String,
        /// The settings in order (parameters, fidelity options, solver method, t-end, dt).
        sets: Vec<(String, String)>,
    },
    /// A Modelica model (its text is [`MODEL_FILE`]).
    Model {
        /// The file name it was exported from (for messages and the model name).
        file: String,
        /// The class (`Measbot.RobotCurrentStep`); by default the file's last model.
        class: Option<String>,
        /// Parameter overrides by flattened path (`motor.resistor.R`).
        sets: Vec<(String, f64)>,
    },
}

/// A configuration with the Modelica text it needs: everything the binary reads.
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    /// What to simulate.
    pub config: Config,
    /// The Modelica text (models only).
    pub modelica: Option<String>,
}

#[derive(Serialize, Deserialize)]
struct Stored {
    measbot_fmu: u32,
    #[serde(flatten)]
    config: Config,
}

impl Source {
    /// A scenario with settings.
    pub fn scenario(name: &str, sets: &[(String, String)]) -> Self {
        Source {
            config: Config::Scenario {
                scenario: name.to_string(),
                sets: sets.to_vec(),
            },
            modelica: None,
        }
    }

    /// The configuration of a [`Run`](measbot_sim::scenario::Run) (the desktop app's): its
    /// settings that differ from the scenario's defaults, numbers in full precision (shortest
    /// round-trip text, not the rounded text of [`Run::differences`](measbot_sim::scenario::Run::differences)).
    pub fn of_run(run: &measbot_sim::scenario::Run) -> Self {
        let exact = |key: &str| -> Option<f64> {
            match key {
                "t-end" => Some(run.t_end),
                "dt" => Some(run.dt),
                k => k.parse::<measbot_sim::params::ParamKey>().ok().map(|k| run.params.get(k)),
            }
        };
        let sets: Vec<(String, String)> = run
            .differences()
            .into_iter()
            .map(|(k, v)| match exact(&k) {
                Some(x) => (k, format!("{x:?}")),
                None => (k, v),
            })
            .collect();
        Self::scenario(run.scenario.name(), &sets)
    }

    /// A Modelica model.
    pub fn model(file: &str, text: &str, class: Option<&str>, sets: &[(String, f64)]) -> Self {
        Source {
            config: Config::Model {
                file: file.to_string(),
                class: class.map(str::to_string),
                sets: sets.to_vec(),
            },
            modelica: Some(text.to_string()),
        }
    }

    /// The text of [`CONFIG_FILE`].
    pub fn config_json(&self) -> String {
        let stored = Stored {
            measbot_fmu: FORMAT,
            config: self.config.clone(),
        };
        // a struct of strings and numbers always serialises
        serde_json::to_string_pretty(&stored).unwrap_or_default() + "\n"
    }

    /// Reads the configuration from a `resources/` directory.
    pub fn read(resources: &std::path::Path) -> Result<Self, String> {
        let path = resources.join(CONFIG_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        let mut source = Self::from_config_json(&text, None).map_err(|e| format!("{}: {e}", path.display()))?;
        if let Config::Model { .. } = source.config {
            let path = resources.join(MODEL_FILE);
            source.modelica = Some(std::fs::read_to_string(&path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?);
        }
        Ok(source)
    }

    /// A configuration from the text of [`CONFIG_FILE`] (and the Modelica text of a model).
    pub fn from_config_json(text: &str, modelica: Option<String>) -> Result<Self, String> {
        let stored: Stored = serde_json::from_str(text).map_err(|e| format!("not a measbot FMU configuration: {e}"))?;
        if stored.measbot_fmu != FORMAT {
            return Err(format!(
                "configuration format {} (this binary reads format {FORMAT})",
                stored.measbot_fmu
            ));
        }
        Ok(Source {
            config: stored.config,
            modelica,
        })
    }

    /// The GUID: a 128-bit FNV-1a hash of the configuration file and the Modelica text, as
    /// `{8-4-4-4-12}` hex digits. Same configuration, same GUID; the binary checks it.
    pub fn guid(&self) -> String {
        let mut bytes = self.config_json().into_bytes();
        bytes.push(0);
        bytes.extend(self.modelica.as_deref().unwrap_or("").as_bytes());
        let h = fnv1a_128(&bytes);
        let hex = format!("{h:032x}");
        format!(
            "{{{}-{}-{}-{}-{}}}",
            &hex[0..8],
            &hex[8..12],
            &hex[12..16],
            &hex[16..20],
            &hex[20..32]
        )
    }

    /// The model's name: the scenario's, or the class's.
    pub fn model_name(&self, class: &str) -> String {
        match &self.config {
            Config::Scenario { scenario, .. } => scenario.clone(),
            Config::Model { .. } => class.to_string(),
        }
    }

    /// The FMI `modelIdentifier` (a C identifier, the binary's file name without `.so`):
    /// `measbot_` and the model name with every other character an underscore.
    pub fn model_identifier(&self, class: &str) -> String {
        let name: String = self
            .model_name(class)
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect();
        format!("measbot_{name}")
    }
}

/// FNV-1a, 128-bit (offset basis and prime of the FNV specification).
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    let mut h = OFFSET;
    for b in bytes {
        h ^= *b as u128;
        h = h.wrapping_mul(PRIME);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_128_matches_the_published_test_vectors() {
        // the FNV test suite: "" → the offset basis, "a" → d228cb696f1a8caf78912b704e4a8964
        assert_eq!(fnv1a_128(b""), 0x6c62272e07bb014262b821756295c58d);
        assert_eq!(fnv1a_128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
    }

    #[test]
    fn the_guid_follows_the_configuration() {
        let a = Source::scenario("robot-current-step", &[]);
        let b = Source::scenario("robot-current-step", &[("arm.mass".into(), "6".into())]);
        assert_eq!(a.guid(), a.clone().guid());
        assert_ne!(a.guid(), b.guid());
        assert_eq!(a.guid().len(), 38);
        assert_eq!(a.model_identifier(""), "measbot_robot_current_step");
    }

    #[test]
    fn a_run_exports_with_its_exact_values() {
        use measbot_sim::params::ParamKey;
        use measbot_sim::scenario::{Run, Scenario};
        let mut run = Run::new(Scenario::RobotCurrentStep);
        run.params.set(ParamKey::ArmMass, 6.123456789).unwrap();
        run.set("fidelity.belt", "rigid").unwrap();
        run.set("t-end", "2.5").unwrap();
        let model = crate::Model::build(&Source::of_run(&run)).unwrap();
        let mass = model.parameters.iter().find(|p| p.name == "arm.mass").unwrap();
        assert_eq!(mass.value, 6.123456789, "not the 6-digit text of Run::differences");
        assert_eq!(model.t_end, 2.5);
        assert!(model.description.contains("fidelity.belt=rigid"), "{}", model.description);
    }

    #[test]
    fn a_configuration_reads_back_from_its_resources() {
        let dir = std::env::temp_dir().join(format!("measbot-fmu-config-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let src = Source::model("m.mo", "model M\nend M;\n", Some("M"), &[("r.R".into(), 2.5)]);
        std::fs::write(dir.join(CONFIG_FILE), src.config_json()).unwrap();
        std::fs::write(dir.join(MODEL_FILE), src.modelica.as_deref().unwrap()).unwrap();
        assert_eq!(Source::read(&dir).unwrap(), src);
        std::fs::remove_file(dir.join(MODEL_FILE)).unwrap();
        let e = Source::read(&dir).unwrap_err();
        assert!(e.contains("model.mo") && e.contains("cannot read"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
