//! When a key is live: which keys of a sweep file each command reads under the rest of the
//! configuration, as one table of rules ([`RULES`]) beside the schema.
//!
//! A key is *inert* for a command when no value of it changes what the command computes: the
//! chain's keys under `dynamics.coefficients = "tooth-only"`, `[flash]` without a flash
//! record, `[dynamics]` in `gearsweep mesh`. Every rule that covers a key and the command
//! must hold for the key to be live; a rule holds when one of its clauses does, a clause when
//! all its requirements on the resolved configuration do, and a rule without clauses never
//! holds. [`check`] refuses a `--set` or a grid axis on an inert key (exit code 2, naming the
//! key, the key that makes it inert and the remedy), refuses two grid points that are the
//! same computation, and returns a one-line note for inert keys written in the file (a file
//! may carry sections for later use). sweeps/README.md, "When a key is live", is this table
//! in prose. The physical scales stored beside the results (F_pm, the half backlash) follow
//! `operating.torque_nm` and `dynamics.f_a` whatever the model; a key that changes only
//! them counts as inert.

use super::{ConfigError, Loaded, SweepFile};

/// A command that reads a sweep file, as the rules tell them apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reader {
    /// `gearsweep mesh`: the gear pair, its tooth stiffness and the operating point.
    Mesh,
    /// `gearsweep chain`: the TEHL chain of one operating point.
    Chain,
    /// `gearsweep tehl line|map|point FILE`: one contact given on the command line.
    Tehl,
    /// `gearsweep orbit`: the dynamics at one Ω.
    Orbit,
    /// `gearsweep basins`: the attractors of one Ω over `[basins]`.
    Basins,
    /// `gearsweep continue`: a branch of periodic orbits.
    Continue,
    /// `gearsweep boundaries`: boundary curves in (Ω, key), over a window of its own.
    Boundaries,
    /// `gearsweep sweep`, `plan`, `slurm submit` (and `run-unit`, which computes their plan).
    Sweep,
}

impl Reader {
    /// The command as a user types it.
    pub fn command(self) -> &'static str {
        match self {
            Reader::Mesh => "gearsweep mesh",
            Reader::Chain => "gearsweep chain",
            Reader::Tehl => "gearsweep tehl",
            Reader::Orbit => "gearsweep orbit",
            Reader::Basins => "gearsweep basins",
            Reader::Continue => "gearsweep continue",
            Reader::Boundaries => "gearsweep boundaries",
            Reader::Sweep => "gearsweep sweep",
        }
    }
}

/// What a requirement asks of the value of its key in the resolved configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Test {
    /// The value is one of these, as written in a sweep file (`chain`, `true`).
    OneOf(&'static [&'static str]),
    /// The key (an optional value or table) is given.
    Given,
    /// The key (an optional value or table) is absent.
    Absent,
    /// The value, a list of strings, does not hold the last part of the key the rule is
    /// asked about (`dynamics.initial.dq`: `"dq"`); absent holds nothing.
    LacksLeaf,
}

/// One requirement of a clause: `key` passes `test`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Req {
    /// Dotted key.
    pub key: &'static str,
    /// What its value must be.
    pub test: Test,
}

/// One rule of the table: the keys it covers are live for its readers only when one of its
/// clauses holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rule {
    /// Dotted keys; a pattern ending in `.` covers a table and everything under it, `*`
    /// every key.
    pub keys: &'static [&'static str],
    /// Keys the patterns cover that this rule leaves alone (same patterns).
    pub except: &'static [&'static str],
    /// The commands the rule is about.
    pub readers: &'static [Reader],
    /// The key is live when every requirement of one clause holds; no clause: never.
    pub live_when: &'static [&'static [Req]],
    /// Why, in a few words a message quotes.
    pub why: &'static str,
}

use Reader::{Basins, Boundaries, Chain, Continue, Mesh, Orbit, Sweep, Tehl};

const fn is(key: &'static str, values: &'static [&'static str]) -> Req {
    Req {
        key,
        test: Test::OneOf(values),
    }
}

const fn given(key: &'static str) -> Req {
    Req {
        key,
        test: Test::Given,
    }
}

const fn absent(key: &'static str) -> Req {
    Req {
        key,
        test: Test::Absent,
    }
}

const fn lacks_leaf(key: &'static str) -> Req {
    Req {
        key,
        test: Test::LacksLeaf,
    }
}

/// The dynamics at one Ω (no flash record).
const ONE_OMEGA: &[Reader] = &[Orbit, Basins, Continue, Boundaries];
/// Every command that integrates the dynamics.
const DYNAMICS: &[Reader] = &[Orbit, Basins, Continue, Boundaries, Sweep];
/// Every command that may solve an oil film.
const FILM_READERS: &[Reader] = &[Chain, Tehl, Orbit, Basins, Continue, Boundaries, Sweep];
/// Every command.
const ALL: &[Reader] = &[
    Mesh, Chain, Tehl, Orbit, Basins, Continue, Boundaries, Sweep,
];

const NEVER: &[&[Req]] = &[];
/// The coefficients from the chain.
const CHAIN_COEFFS: &[Req] = &[is("dynamics.coefficients", &["chain"])];
/// The coefficients from the chain with an oil film.
const CHAIN_FILM: &[Req] = &[
    is("dynamics.coefficients", &["chain"]),
    is("chain.variant", &["isothermal", "thermal"]),
];
/// ... at the operating speed.
const CHAIN_FILM_FIXED: &[Req] = &[
    is("dynamics.coefficients", &["chain"]),
    is("chain.variant", &["isothermal", "thermal"]),
    is("chain.speed", &["sweep"]),
];
/// The coefficients as a table in speed.
const FOLLOW: &[Req] = &[
    is("dynamics.coefficients", &["chain"]),
    is("chain.speed", &["follow-omega"]),
];
/// A sweep that records the flash temperature under the dynamic load (not a basin sweep).
const FLASH: &[Req] = &[is("dynamics.record.flash", &["true"]), absent("basins")];

/// The keys the oil film reads (line contact): the oil, the solids' elastic and thermal
/// properties, the load and the TEHL solver, with the chain's table of solutions.
const FILM_KEYS: &[&str] = &[
    "lubricant.",
    "tehl.",
    "solids.e_reduced_pa",
    "solids.conductivity_w_per_m_k",
    "solids.specific_heat_j_per_kg_k",
    "chain.table_nodes_per_side",
    "chain.max_film_layers",
    "chain.max_table_nodes_per_side",
    "chain.table_tolerance",
    "chain.line_points",
];
/// Keys of the point contact (model §6) and the keys the rules treat on their own.
const FILM_EXCEPT: &[&str] = &["tehl.point.", "tehl.thermal"];

/// A physical half backlash: f_a = F_pm/(k_m b) follows the torque (model §14).
const PHYSICAL_B: &[Req] = &[given("dynamics.half_backlash_um")];
/// A physical transmission error: f_m = e1/b follows the torque through b = F_pm/(f_a k_m).
const PHYSICAL_E: &[Req] = &[given("dynamics.transmission_error_um")];
const TORQUE_WHY: &str = "the dimensionless dynamics reads the torque only through the chain's \
                          film, the flash record, or f_a = F_pm/(k_m b) and f_m = e1/b at a \
                          physical half backlash or transmission error (model §14)";

const COEFFS_WHY: &str = "the dynamics reads the oil film only through the chain's k̄, ḡ";
const COEFFS_FLASH_WHY: &str =
    "a sweep reads the oil film only through the chain's k̄, ḡ or the flash record";

/// The rules. Every rule that covers a key and a command must hold for the key to be live
/// there; `name` and `description` are always live.
pub const RULES: &[Rule] = &[
    // what each command reads at all
    Rule {
        keys: &["*"],
        except: &[
            "gear.",
            "stiffness.",
            "operating.",
            "solids.density_kg_per_m3",
        ],
        readers: &[Mesh],
        live_when: NEVER,
        why: "`gearsweep mesh` reads the gear pair, its tooth stiffness, the blanks' density and \
              the operating point only",
    },
    Rule {
        keys: &["*"],
        except: &["lubricant.", "solids.", "tehl."],
        readers: &[Tehl],
        live_when: NEVER,
        why: "`gearsweep tehl` solves the contact its command line gives with the file's \
              [lubricant], [solids] and [tehl] only",
    },
    Rule {
        keys: &[
            "dynamics.",
            "sweep.",
            "flash.",
            "basins.",
            "chain.speed",
            "chain.speed_nodes",
        ],
        except: &["dynamics.f_a", "dynamics.half_backlash_um"],
        readers: &[Chain],
        live_when: NEVER,
        why: "`gearsweep chain` solves the chain at operating.speed_rpm and hands the dynamics \
              only the half backlash's scale of ḡ (f_a or dynamics.half_backlash_um)",
    },
    Rule {
        keys: &["gear.clearance_coeff"],
        except: &[],
        readers: ALL,
        live_when: NEVER,
        why: "the involute contact does not use the clearance (it is recorded only)",
    },
    Rule {
        keys: &["tehl.thermal"],
        except: &[],
        readers: &[Mesh, Chain, Orbit, Basins, Continue, Boundaries, Sweep],
        live_when: NEVER,
        why: "only `gearsweep tehl line` reads it; chain.variant says which film the chain uses",
    },
    // the oil film, in the dynamics
    Rule {
        keys: FILM_KEYS,
        except: FILM_EXCEPT,
        readers: ONE_OMEGA,
        live_when: &[CHAIN_FILM],
        why: COEFFS_WHY,
    },
    Rule {
        keys: FILM_KEYS,
        except: FILM_EXCEPT,
        readers: &[Sweep],
        live_when: &[CHAIN_FILM, FLASH],
        why: COEFFS_FLASH_WHY,
    },
    Rule {
        keys: &["operating.torque_nm"],
        except: &[],
        readers: ONE_OMEGA,
        live_when: &[CHAIN_FILM, PHYSICAL_B, PHYSICAL_E],
        why: TORQUE_WHY,
    },
    Rule {
        keys: &["operating.torque_nm"],
        except: &[],
        readers: &[Sweep],
        live_when: &[CHAIN_FILM, FLASH, PHYSICAL_B, PHYSICAL_E],
        why: TORQUE_WHY,
    },
    Rule {
        keys: &["operating.speed_rpm"],
        except: &[],
        readers: ONE_OMEGA,
        live_when: &[CHAIN_FILM_FIXED],
        why: "the dynamics reads the operating speed only through the chain's film at a fixed \
              speed; follow-omega takes each Ω's",
    },
    Rule {
        keys: &["operating.speed_rpm"],
        except: &[],
        readers: &[Sweep],
        live_when: &[CHAIN_FILM_FIXED, FLASH],
        why: "a sweep reads the operating speed only through the chain's film at a fixed speed \
              (follow-omega takes each Ω's) or the flash record",
    },
    Rule {
        keys: &[
            "friction.",
            "chain.friction_order",
            "chain.table_load_nodes",
        ],
        except: &[],
        readers: DYNAMICS,
        live_when: &[CHAIN_FILM],
        why: "the dynamics reads the friction only through the chain's ḡ; a flash record spans \
              its own loads ([flash])",
    },
    Rule {
        keys: &["chain.variant", "chain.speed"],
        except: &[],
        readers: DYNAMICS,
        live_when: &[CHAIN_COEFFS],
        why: "the dynamics runs the chain only for its coefficients; a flash record solves the \
              thermal film at the operating speed whatever the variant",
    },
    Rule {
        keys: &["chain.speed_nodes"],
        except: &[],
        readers: DYNAMICS,
        live_when: &[FOLLOW],
        why: "only the chain's table in speed has speed nodes",
    },
    Rule {
        keys: &[
            "tehl.point.",
            "chain.contact",
            "chain.point_ry_over_rx",
            "chain.point_load_length_mm",
        ],
        except: &[],
        readers: DYNAMICS,
        live_when: NEVER,
        why: "the dynamics' coefficients come from the chain's line-contact table: the point \
              contact at the critical points (chain.contact = \"point\") is solved for \
              `gearsweep chain`'s comparison only",
    },
    Rule {
        keys: &[
            "tehl.point.",
            "chain.point_ry_over_rx",
            "chain.point_load_length_mm",
        ],
        except: &[],
        readers: &[Chain],
        live_when: &[&[is("chain.contact", &["point"])]],
        why: "the chain solves the point contact only at chain.contact = \"point\"",
    },
    // within a table: keys another key of it switches off
    Rule {
        keys: &["friction.roughness_um", "friction.xu_kahraman_b"],
        except: &[],
        readers: FILM_READERS,
        live_when: &[&[is("friction.model", &["xu-kahraman"])]],
        why: "the film's own traction does not use Xu & Kahraman's fit",
    },
    Rule {
        keys: &["tehl.tangent_load_step"],
        except: &[],
        readers: &[Chain, Orbit, Basins, Continue, Boundaries, Sweep],
        live_when: &[&[is("tehl.oil_stiffness", &["tangent"])]],
        why: "only the tangent film stiffness perturbs the load",
    },
    Rule {
        keys: &["lubricant.roelands_z", "lubricant.roelands_s0"],
        except: &[],
        readers: FILM_READERS,
        live_when: &[&[
            is("lubricant.viscosity", &["roelands"]),
            is("lubricant.derive_roelands", &["false"]),
        ]],
        why: "the printed Roelands indices are used only by the Roelands law when not derived \
              from α and β",
    },
    Rule {
        keys: &[
            "lubricant.derive_roelands",
            "lubricant.roelands_c_per_pa",
            "lubricant.roelands_ln_inv_eta_inf",
            "lubricant.roelands_t_inf_k",
        ],
        except: &[],
        readers: FILM_READERS,
        live_when: &[&[is("lubricant.viscosity", &["roelands"])]],
        why: "the Barus law has no Roelands constants",
    },
    Rule {
        keys: &["lubricant.eyring_stress_pa"],
        except: &[],
        readers: FILM_READERS,
        live_when: &[&[is("lubricant.rheology", &["eyring"])]],
        why: "a Newtonian oil has no Eyring stress",
    },
    Rule {
        keys: &[
            "lubricant.limiting_shear_stress_pa",
            "lubricant.limiting_shear_slope",
        ],
        except: &[],
        readers: FILM_READERS,
        live_when: &[&[is("lubricant.limiting_shear", &["true"])]],
        why: "the limiting shear stress applies only with lubricant.limiting_shear = true",
    },
    // the dynamics' own tables
    Rule {
        keys: &["dynamics.explicit."],
        except: &[],
        readers: DYNAMICS,
        live_when: &[&[is("dynamics.coefficients", &["explicit"])]],
        why: "the explicit harmonics are the coefficients only with dynamics.coefficients = \
              \"explicit\"",
    },
    Rule {
        // not support_stiffness, support_damping: the 1-DOF run integrates the bearings' tangent
        // components too, and they move its step sizes (results differ at 1e-12)
        keys: &[
            "dynamics.mass_ratio_pinion",
            "dynamics.mass_ratio_gear",
            "dynamics.initial.y_p",
            "dynamics.initial.y_g",
            "dynamics.initial.z_p",
            "dynamics.initial.z_g",
            "dynamics.initial.dy_p",
            "dynamics.initial.dy_g",
            "dynamics.initial.dz_p",
            "dynamics.initial.dz_g",
        ],
        except: &[],
        readers: DYNAMICS,
        live_when: &[&[is("dynamics.model", &["5dof"])]],
        why: "the 1-DOF model has no bearings",
    },
    Rule {
        keys: &["dynamics.record.flash", "flash."],
        except: &[],
        readers: ONE_OMEGA,
        live_when: NEVER,
        why: "only a sweep records the flash temperature under the dynamic load",
    },
    Rule {
        keys: &["dynamics.record.flash"],
        except: &[],
        readers: &[Sweep],
        live_when: &[&[absent("basins")]],
        why: "a basin sweep records no flash temperature",
    },
    Rule {
        keys: &["flash."],
        except: &[],
        readers: &[Sweep],
        live_when: &[FLASH],
        why: "[flash] is read only by the flash record",
    },
    Rule {
        keys: &["dynamics.record.sensitivity"],
        except: &[],
        readers: &[Basins, Sweep],
        live_when: &[&[absent("basins")]],
        why: "a basin study runs each initial condition once, without a sensitivity rerun",
    },
    // the Ω range and the basins
    Rule {
        keys: &["sweep.omega_min", "sweep.omega_max"],
        except: &[],
        readers: &[Boundaries],
        live_when: NEVER,
        why: "the window comes from the command line, and a table in speed spans the window",
    },
    Rule {
        keys: &["sweep.omega_min", "sweep.omega_max"],
        except: &[],
        readers: &[Orbit, Basins, Continue],
        live_when: &[FOLLOW],
        why: "one Ω comes from the command line; the range only spans the chain's table in \
              speed",
    },
    Rule {
        keys: &["sweep."],
        except: &["sweep.omega_min", "sweep.omega_max"],
        readers: ONE_OMEGA,
        live_when: NEVER,
        why: "one Ω comes from the command line",
    },
    Rule {
        keys: &["sweep.mode"],
        except: &[],
        readers: &[Sweep],
        live_when: &[&[absent("basins")]],
        why: "a basin sweep starts every Ω from every initial condition, without branches",
    },
    Rule {
        keys: &["sweep.direction"],
        except: &[],
        readers: &[Sweep],
        live_when: &[&[
            is("sweep.mode", &["continuation", "shooting"]),
            absent("basins"),
        ]],
        why: "only a continuation has a direction",
    },
    Rule {
        keys: &["basins."],
        except: &[],
        readers: &[Orbit, Continue, Boundaries],
        live_when: NEVER,
        why: "[basins] is read only by `gearsweep basins` and a basin sweep",
    },
    Rule {
        keys: &["basins.seed"],
        except: &[],
        readers: &[Basins, Sweep],
        live_when: &[&[given("basins.samples")]],
        why: "the seed draws random samples, not a grid of points",
    },
    Rule {
        keys: &["dynamics.initial."],
        except: &[],
        readers: &[Basins, Sweep],
        live_when: &[&[lacks_leaf("basins.components")]],
        why: "the basins' initial conditions span this component",
    },
    Rule {
        keys: &["basins.block", "basins.match_distance"],
        except: &[],
        readers: &[Basins],
        live_when: NEVER,
        why: "`gearsweep basins` maps one Ω in one block (a sweep cuts the starts into blocks \
              and follows the attractors across Ω)",
    },
];

/// Top-level keys every command reads (the results directory, the stored description).
const ALWAYS_LIVE: &[&str] = &["name", "description"];

/// Whether `pattern` (a dotted key, a table ending in `.`, or `*`) covers `key`.
fn covers(pattern: &str, key: &str) -> bool {
    pattern == "*" || pattern == key || (pattern.ends_with('.') && key.starts_with(pattern))
}

impl Rule {
    /// Whether the rule is about `key` in `reader`.
    pub fn applies(&self, reader: Reader, key: &str) -> bool {
        self.readers.contains(&reader)
            && self.keys.iter().any(|p| covers(p, key))
            && !self.except.iter().any(|p| covers(p, key))
    }
}

/// The value of a dotted key in a tree.
pub fn lookup<'a>(tree: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let mut cur = tree.get(parts.next()?)?;
    for p in parts {
        cur = cur.as_table()?.get(p)?;
    }
    Some(cur)
}

/// A value as a sweep file writes it, for a message.
fn shown(v: Option<&toml::Value>) -> String {
    match v {
        None => "absent".to_string(),
        Some(toml::Value::String(s)) => format!("{s:?}"),
        Some(v) => v.to_string(),
    }
}

/// An allowed value as a sweep file writes it (`true`, `false` bare, words quoted).
fn literal(v: &str) -> String {
    if v == "true" || v == "false" {
        v.to_string()
    } else {
        format!("{v:?}")
    }
}

impl Req {
    /// Whether the requirement holds in `tree` for a rule asked about `key`.
    fn holds(&self, tree: &toml::Table, key: &str) -> bool {
        let v = lookup(tree, self.key);
        match self.test {
            Test::OneOf(values) => v.is_some_and(|v| {
                let s = match v {
                    toml::Value::String(s) => s.clone(),
                    other => other.to_string(),
                };
                values.contains(&s.as_str())
            }),
            Test::Given => v.is_some(),
            Test::Absent => v.is_none(),
            Test::LacksLeaf => {
                let leaf = key.rsplit('.').next().unwrap_or(key);
                !v.and_then(|v| v.as_array())
                    .is_some_and(|a| a.iter().any(|x| x.as_str() == Some(leaf)))
            }
        }
    }

    /// The requirement as a condition: `dynamics.coefficients = "chain"`.
    fn wanted(&self, key: &str) -> String {
        let leaf = key.rsplit('.').next().unwrap_or(key);
        match self.test {
            Test::OneOf(values) => {
                let v: Vec<String> = values.iter().map(|v| literal(v)).collect();
                format!("{} = {}", self.key, v.join(" or "))
            }
            Test::Given => format!("{} given", self.key),
            Test::Absent => format!("no [{}]", self.key),
            Test::LacksLeaf => format!("{} without {leaf:?}", self.key),
        }
    }

    /// What the configuration has instead: `dynamics.coefficients = "tooth-only"`.
    fn found(&self, tree: &toml::Table, key: &str) -> String {
        let leaf = key.rsplit('.').next().unwrap_or(key);
        match self.test {
            Test::OneOf(_) => format!("{} = {}", self.key, shown(lookup(tree, self.key))),
            Test::Given => format!("no {}", self.key),
            Test::Absent => format!("[{}] given", self.key),
            Test::LacksLeaf => format!("{} holds {leaf:?}", self.key),
        }
    }

    /// The change that makes it hold: `dynamics.coefficients = "chain"`.
    fn remedy(&self, key: &str) -> String {
        let leaf = key.rsplit('.').next().unwrap_or(key);
        match self.test {
            Test::OneOf(values) => format!("{} = {}", self.key, literal(values[0])),
            Test::Given => format!("give {}", self.key),
            Test::Absent => format!("remove [{}]", self.key),
            Test::LacksLeaf => format!("drop {leaf:?} from {}", self.key),
        }
    }
}

/// Why a key changes nothing in one command at one configuration.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Inert {
    /// The key.
    pub key: String,
    /// The command.
    pub reader: Reader,
    /// The keys that make it inert (a requirement's key), empty when no value of another key
    /// makes it live in this command.
    pub because_of: Vec<String>,
    /// Their values here, as a file writes them (`dynamics.coefficients = "tooth-only"`).
    pub found: Vec<String>,
    /// Why, one clause per rule that does not hold.
    pub cause: String,
    /// What makes it live, when something in this command can.
    pub remedy: Option<String>,
}

impl std::fmt::Display for Inert {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` changes nothing in `{}`: {}",
            self.key,
            self.reader.command(),
            self.cause
        )?;
        match &self.remedy {
            Some(r) => write!(f, "; to use it, set {r}"),
            None => write!(f, "; no setting makes it live there"),
        }
    }
}

/// Whether `key` is inert for `reader` at the resolved configuration `tree` (a
/// [`SweepFile`] as a TOML tree, [`resolved_tree`]); `None` when it is live.
pub fn inert_in(tree: &toml::Table, reader: Reader, key: &str) -> Option<Inert> {
    if ALWAYS_LIVE.contains(&key) {
        return None;
    }
    let failing: Vec<Failed> = RULES
        .iter()
        .filter(|r| r.applies(reader, key))
        .filter_map(|r| Failed::of(r, tree, key))
        .collect();
    if failing.is_empty() {
        return None;
    }
    let mut inert = Inert {
        key: key.to_string(),
        reader,
        because_of: Vec::new(),
        found: Vec::new(),
        cause: String::new(),
        remedy: None,
    };
    let mut remedies = Vec::new();
    for f in &failing {
        for (k, v) in &f.found {
            push_new(&mut inert.because_of, k.to_string());
            push_new(&mut inert.found, v.clone());
        }
        remedies.extend(f.remedy.clone());
    }
    let causes: Vec<&str> = failing.iter().map(|f| f.cause.as_str()).collect();
    inert.cause = causes.join("; ");
    let never = failing.iter().any(|f| f.remedy.is_none());
    inert.remedy = (!never).then(|| remedies.join(" and "));
    Some(inert)
}

fn push_new(list: &mut Vec<String>, item: String) {
    if !list.contains(&item) {
        list.push(item);
    }
}

/// A rule that does not hold for a key: why, the requirements that fail with their values
/// here, and the change that makes it hold (none for a rule without clauses).
struct Failed {
    cause: String,
    found: Vec<(&'static str, String)>,
    remedy: Option<String>,
}

impl Failed {
    /// `rule` asked about `key` at `tree`, when it does not hold.
    fn of(rule: &Rule, tree: &toml::Table, key: &str) -> Option<Failed> {
        let holds = |q: &Req| q.holds(tree, key);
        if rule.live_when.iter().any(|c| c.iter().all(holds)) {
            return None;
        }
        if rule.live_when.is_empty() {
            return Some(Failed {
                cause: rule.why.to_string(),
                found: Vec::new(),
                remedy: None,
            });
        }
        let when: Vec<String> = rule
            .live_when
            .iter()
            .map(|c| {
                c.iter()
                    .map(|q| q.wanted(key))
                    .collect::<Vec<_>>()
                    .join(" and ")
            })
            .collect();
        let mut found: Vec<(&'static str, String)> = Vec::new();
        for q in rule.live_when.iter().flat_map(|c| c.iter()) {
            let f = (q.key, q.found(tree, key));
            if !holds(q) && !found.contains(&f) {
                found.push(f);
            }
        }
        let here: Vec<&str> = found.iter().map(|(_, v)| v.as_str()).collect();
        // the clause that needs the fewest changes
        let easiest = rule
            .live_when
            .iter()
            .min_by_key(|c| c.iter().filter(|q| !holds(q)).count())
            .expect("a conditional rule has a clause");
        let fix: Vec<String> = easiest
            .iter()
            .filter(|q| !holds(q))
            .map(|q| q.remedy(key))
            .collect();
        Some(Failed {
            cause: format!(
                "here {}, and it is read only with {} ({})",
                here.join(", "),
                when.join(", or "),
                rule.why
            ),
            found,
            remedy: Some(fix.join(" and ")),
        })
    }
}

/// A validated sweep as the TOML tree the rules read (defaults filled in, options that are
/// not given absent, and f_a, f_m absent where a physical key determines them: the tree
/// reads back as the same sweep).
pub fn resolved_tree(file: &SweepFile) -> toml::Table {
    let mut tree = toml::Table::try_from(file).unwrap_or_default();
    if let Some(d) = tree.get_mut("dynamics").and_then(|d| d.as_table_mut()) {
        for (physical, dimensionless) in [
            ("half_backlash_um", "f_a"),
            ("transmission_error_um", "f_m"),
        ] {
            if d.contains_key(physical) {
                d.remove(dimensionless);
            }
        }
    }
    tree
}

/// Whether `key` is inert at every one of `points` (resolved trees): the reason at the
/// first, else `None`.
pub fn inert_everywhere(points: &[toml::Table], reader: Reader, key: &str) -> Option<Inert> {
    let mut first = None;
    for tree in points {
        let why = inert_in(tree, reader, key)?;
        first.get_or_insert(why);
    }
    first
}

/// The dotted leaf keys of a tree (a table value is its leaves; arrays are leaves).
pub fn leaf_keys(tree: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in tree {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) if !t.is_empty() => leaf_keys(t, &key, out),
            _ => out.push(key),
        }
    }
}

/// How a command uses the grid points it is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GridUse {
    /// It computes every grid point (`sweep`, `plan`, `slurm submit`): an inert axis and two
    /// points that are the same computation are refused.
    Every,
    /// It computes one chosen point (`--point`): the axes are keys of the file like others.
    One,
}

/// The verdict of `reader` on `loaded` at its resolved grid points `points` (the file itself
/// without a grid; the chosen point for a one-point command): an error for a `--set` on a
/// key inert at every point, for an inert grid axis or two grid points that are the same
/// computation (`GridUse::Every`); otherwise the notes, one line each, for inert keys
/// written in the file.
pub fn check(
    loaded: &Loaded,
    points: &[&SweepFile],
    reader: Reader,
    grid: GridUse,
) -> Result<Vec<String>, ConfigError> {
    let file = loaded.path.display().to_string();
    let trees: Vec<toml::Table> = points.iter().map(|p| resolved_tree(p)).collect();
    let set_keys = set_leaves(&loaded.overrides);
    for key in &set_keys {
        if let Some(why) = inert_everywhere(&trees, reader, key) {
            return Err(inert_error(&file, "--set", why));
        }
    }
    let axes: Vec<String> = loaded
        .tree
        .get("grid")
        .and_then(|g| g.as_table())
        .map(|g| g.keys().cloned().collect())
        .unwrap_or_default();
    if grid == GridUse::Every {
        for axis in &axes {
            if let Some(why) = inert_everywhere(&trees, reader, axis) {
                return Err(inert_error(&file, "the grid axis", why));
            }
        }
        same_points(&file, &trees, reader)?;
    }
    let mut written = Vec::new();
    if let Ok(own) = loaded.text.parse::<toml::Table>() {
        leaf_keys(&own, "", &mut written);
    }
    written.retain(|k| !k.starts_with("grid.") && !set_keys.contains(k));
    if grid == GridUse::One {
        written.extend(axes);
    }
    Ok(notes(&file, &trees, reader, &written))
}

/// The leaf keys `--set` overrides give (a table value is its leaves), grid axes aside: they
/// are checked with the file's.
fn set_leaves(overrides: &[String]) -> Vec<String> {
    let mut leaves = Vec::new();
    for spec in overrides {
        let Some((key, raw)) = spec.split_once('=') else {
            continue;
        };
        let key = key.trim();
        if key == "grid" || key.starts_with("grid.") {
            continue;
        }
        match super::parse_value(raw.trim()) {
            toml::Value::Table(t) if !t.is_empty() => leaf_keys(&t, key, &mut leaves),
            _ => leaves.push(key.to_string()),
        }
    }
    leaves
}

fn inert_error(file: &str, given: &'static str, why: Inert) -> ConfigError {
    ConfigError::Inert {
        file: file.to_string(),
        given,
        why: Box::new(why),
    }
}

/// The note for inert keys written in the file: one line, the keys and the values that make
/// them inert (a `--set` of one gives the whole reason).
fn notes(file: &str, trees: &[toml::Table], reader: Reader, written: &[String]) -> Vec<String> {
    let mut keys = Vec::new();
    let mut found: Vec<String> = Vec::new();
    for key in written {
        let Some(why) = inert_everywhere(trees, reader, key) else {
            continue;
        };
        keys.push(key.clone());
        for f in why.found {
            if !found.contains(&f) {
                found.push(f);
            }
        }
    }
    if keys.is_empty() {
        return Vec::new();
    }
    let verb = if keys.len() == 1 { "changes" } else { "change" };
    let with = if found.is_empty() {
        String::new()
    } else {
        format!(" with {}", found.join(", "))
    };
    vec![format!(
        "note: {file}: {} {verb} nothing in `{}`{with} (sweeps/README.md, When a key is live; \
         a --set of one says why)",
        condensed(&keys),
        reader.command()
    )]
}

/// Keys for a note: a table's keys as `n keys of [table]` when there are more than three.
fn condensed(keys: &[String]) -> String {
    let table = |k: &str| {
        k.rsplit_once('.')
            .map_or(String::new(), |(t, _)| t.to_string())
    };
    let mut out: Vec<String> = Vec::new();
    let mut done: Vec<String> = Vec::new();
    for k in keys {
        let t = table(k);
        if done.contains(&t) {
            continue;
        }
        let same: Vec<&String> = keys.iter().filter(|o| table(o) == t).collect();
        if same.len() > 3 && !t.is_empty() {
            out.push(format!("{} keys of [{t}]", same.len()));
            done.push(t);
        } else {
            out.push(k.clone());
        }
    }
    out.join(", ")
}

/// A resolved tree without its inert keys: two grid points with the same canonical tree are
/// the same computation.
fn canonical(tree: &toml::Table, reader: Reader) -> toml::Table {
    let mut keys = Vec::new();
    leaf_keys(tree, "", &mut keys);
    let mut out = tree.clone();
    for key in keys.iter().filter(|k| inert_in(tree, reader, k).is_some()) {
        remove_dotted(&mut out, key);
    }
    out
}

fn remove_dotted(tree: &mut toml::Table, key: &str) {
    match key.split_once('.') {
        None => {
            tree.remove(key);
        }
        Some((head, rest)) => {
            if let Some(t) = tree.get_mut(head).and_then(|v| v.as_table_mut()) {
                remove_dotted(t, rest);
            }
        }
    }
}

/// Refuse two grid points that are the same computation, naming a key they differ in.
fn same_points(file: &str, trees: &[toml::Table], reader: Reader) -> Result<(), ConfigError> {
    let canon: Vec<toml::Table> = trees.iter().map(|t| canonical(t, reader)).collect();
    for j in 1..canon.len() {
        let Some(i) = (0..j).find(|&i| canon[i] == canon[j]) else {
            continue;
        };
        let mut keys = Vec::new();
        leaf_keys(&trees[j], "", &mut keys);
        let differ: Vec<String> = keys
            .into_iter()
            .filter(|k| k != "grid" && !k.starts_with("grid."))
            .filter(|k| lookup(&trees[i], k) != lookup(&trees[j], k))
            .collect();
        let reason = match differ.iter().find_map(|k| inert_in(&trees[j], reader, k)) {
            Some(why) => format!("they differ only in {}, and {why}", differ.join(", ")),
            None => "their resolved configurations are identical".to_string(),
        };
        return Err(ConfigError::SameGridPoints {
            file: file.to_string(),
            first: i,
            second: j,
            reason,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A configuration with every optional key and table given, as the rules read it.
    fn full_tree() -> toml::Table {
        let text = "name = \"t\"\n[dynamics]\nmass_ratio_pinion = 0.5\nmass_ratio_gear = 0.1\n\
                    half_backlash_um = 60.0\ntransmission_error_um = 3.0\n\
                    [dynamics.initial]\nq = 1.1\n[tehl.point]\nlevels = 4\n\
                    [basins]\nsamples = 10\n";
        // every key serialised, f_a and f_m beside the physical keys too
        toml::Table::try_from(SweepFile::from_toml_str(text).unwrap()).unwrap()
    }

    fn is_table(tree: &toml::Table, key: &str) -> bool {
        lookup(tree, key).is_some_and(|v| v.is_table())
    }

    /// Every pattern and requirement names a key of the schema, and every allowed value of a
    /// requirement is one the key accepts: a renamed key cannot leave a rule behind.
    #[test]
    fn every_rule_names_keys_and_values_of_the_schema() {
        let tree = full_tree();
        let pattern_ok = |p: &str| {
            p == "*"
                || p.strip_suffix('.').is_some_and(|t| is_table(&tree, t))
                || lookup(&tree, p).is_some_and(|v| !v.is_table())
        };
        for rule in RULES {
            for p in rule.keys.iter().chain(rule.except) {
                assert!(pattern_ok(p), "{p} is not a key or table of a sweep file");
            }
            for q in rule.live_when.iter().flat_map(|c| c.iter()) {
                assert!(lookup(&tree, q.key).is_some(), "{} is not a key", q.key);
                if let Test::OneOf(values) = q.test {
                    for v in values {
                        let mut t = tree.clone();
                        let value = match *v {
                            "true" | "false" => toml::Value::Boolean(*v == "true"),
                            w => toml::Value::String(w.to_string()),
                        };
                        super::super::set_dotted(&mut t, q.key, value).unwrap();
                        // deserialisation alone: a value may need others to validate
                        let parsed: Result<SweepFile, _> = toml::Value::Table(t).try_into();
                        assert!(parsed.is_ok(), "{} = {v} is not a value of the key", q.key);
                    }
                }
            }
        }
    }

    /// No rule makes a key's liveness depend on the key itself.
    #[test]
    fn no_rule_conditions_a_key_on_itself() {
        let mut keys = Vec::new();
        leaf_keys(&full_tree(), "", &mut keys);
        for rule in RULES {
            for q in rule.live_when.iter().flat_map(|c| c.iter()) {
                for reader in rule.readers {
                    assert!(
                        !rule.applies(*reader, q.key),
                        "a rule on {} for {reader:?} depends on it",
                        q.key
                    );
                }
            }
        }
    }

    #[test]
    fn the_chain_is_inert_under_tooth_only_coefficients_and_says_which_key_and_what_to_set() {
        let tree = resolved_tree(&SweepFile::from_toml_str("name = \"t\"").unwrap());
        let why = inert_in(&tree, Reader::Orbit, "chain.variant").unwrap();
        assert_eq!(why.because_of, vec!["dynamics.coefficients".to_string()]);
        let text = why.to_string();
        assert!(
            text.contains("dynamics.coefficients = \"tooth-only\"")
                && text.contains("set dynamics.coefficients = \"chain\""),
            "{text}"
        );
        assert!(inert_in(&tree, Reader::Chain, "chain.variant").is_none());
        assert!(inert_in(&tree, Reader::Orbit, "dynamics.f_m").is_none());
        assert!(inert_in(&tree, Reader::Orbit, "name").is_none());
        // a flash record reads the oil, not the chain's variant
        let flash = "name = \"t\"\n[dynamics.record]\nflash = true\n";
        let tree = resolved_tree(&SweepFile::from_toml_str(flash).unwrap());
        assert!(inert_in(&tree, Reader::Sweep, "lubricant.eta0_pa_s").is_none());
        assert!(inert_in(&tree, Reader::Orbit, "lubricant.eta0_pa_s").is_some());
        assert!(inert_in(&tree, Reader::Sweep, "chain.variant").is_some());
        assert!(inert_in(&tree, Reader::Sweep, "friction.roughness_um").is_some());
    }

    #[test]
    fn a_key_no_setting_makes_live_says_so() {
        let tree = resolved_tree(&SweepFile::from_toml_str("name = \"t\"").unwrap());
        let why = inert_in(&tree, Reader::Mesh, "dynamics.f_m").unwrap();
        assert_eq!(why.remedy, None);
        assert!(
            why.to_string().contains("no setting makes it live"),
            "{why}"
        );
        let why = inert_in(&tree, Reader::Orbit, "tehl.point.nodes").unwrap();
        assert!(why.to_string().contains("chain.contact"), "{why}");
    }

    #[test]
    fn notes_condense_a_table_and_name_the_cause_once() {
        let keys: Vec<String> = [
            "lubricant.a",
            "lubricant.b",
            "lubricant.c",
            "lubricant.d",
            "x.y",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        assert_eq!(condensed(&keys), "4 keys of [lubricant], x.y");
    }
}
