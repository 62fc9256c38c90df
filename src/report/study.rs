//! The study's own event list (its §7; model §19), kept as data in `docs/study-events.toml` with
//! the sentence each number comes from, and its distance to the nearest computed event of the
//! same type (jump and fold answer each other) on grid points of the same variant.

use super::events::{Event, EventType};
use super::series::BranchKind;
use super::ReportError;
use serde::{Deserialize, Serialize};

/// The data file, compiled in so the binary needs no repository.
const STUDY_EVENTS: &str = include_str!("../../docs/study-events.toml");

/// One event the study reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyEvent {
    /// `no-flash` (the study's "without flash temperature") or `thermal` ("with").
    pub variant: String,
    /// Its type.
    #[serde(rename = "type")]
    pub kind: EventType,
    /// Ω as printed.
    pub omega: f64,
    /// The sentence it comes from, verbatim.
    pub sentence: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    event: Vec<StudyEvent>,
}

/// The study's events.
pub fn study_events() -> Result<Vec<StudyEvent>, ReportError> {
    toml::from_str::<StudyFile>(STUDY_EVENTS)
        .map(|f| f.event)
        .map_err(|e| ReportError::StudyData(e.to_string()))
}

/// A computed event near a study event.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Nearest {
    /// Its type.
    #[serde(rename = "type")]
    pub kind: EventType,
    /// Its Ω.
    pub omega: f64,
    /// Computed minus the study's Ω.
    pub distance: f64,
    /// Branch.
    pub branch: BranchKind,
    /// Grid point label.
    pub grid_point: String,
    /// Source.
    pub source: String,
    /// From → to.
    pub from: String,
    /// To.
    pub to: String,
}

/// One study event with the nearest computed ones.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyRow {
    /// The study's event.
    pub study: StudyEvent,
    /// Nearest computed event of the same type on the same variant.
    pub nearest_same_type: Option<Nearest>,
    /// Nearest computed event of any type on the same variant (hysteresis excluded).
    pub nearest_any: Option<Nearest>,
}

fn nearest<'a>(study: &StudyEvent, events: impl Iterator<Item = &'a Event>) -> Option<Nearest> {
    events
        .min_by(|a, b| {
            (a.omega - study.omega)
                .abs()
                .total_cmp(&(b.omega - study.omega).abs())
        })
        .map(|e| Nearest {
            kind: e.kind,
            omega: e.omega,
            distance: e.omega - study.omega,
            branch: e.branch,
            grid_point: e.grid_point.clone(),
            source: e.source.clone(),
            from: e.from.clone(),
            to: e.to.clone(),
        })
}

/// Each study event against `events`; `variant(e)` names the variant of an event's grid point.
pub fn compare(
    study: &[StudyEvent],
    events: &[Event],
    variant: &dyn Fn(&Event) -> String,
) -> Vec<StudyRow> {
    study
        .iter()
        .map(|s| {
            let same_variant = || {
                events
                    .iter()
                    .filter(|e| e.kind != EventType::Hysteresis && variant(e) == s.variant)
            };
            StudyRow {
                study: s.clone(),
                nearest_same_type: nearest(s, same_variant().filter(|e| s.kind.matches(e.kind))),
                nearest_any: nearest(s, same_variant()),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The study's text, from the file `GEARSWEEP_STUDY_TEXT` names (the study is not part of
    /// the repository); None when the variable is unset or empty.
    fn study_text() -> Option<String> {
        let path = std::env::var("GEARSWEEP_STUDY_TEXT").ok()?;
        if path.is_empty() {
            return None;
        }
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("GEARSWEEP_STUDY_TEXT = {path}: {e}"));
        Some(text)
    }

    #[test]
    fn every_number_is_in_its_sentence_and_every_sentence_in_the_study() {
        let events = study_events().unwrap();
        assert_eq!(events.len(), 18);
        for e in &events {
            assert!(e.sentence.contains(&format!("{:.4}", e.omega)), "{e:?}");
            assert!(e.variant == "no-flash" || e.variant == "thermal");
        }
        // The study is not part of the repository: its sentences are compared only with the
        // text GEARSWEEP_STUDY_TEXT names.
        let Some(text) = study_text() else {
            eprintln!(
                "GEARSWEEP_STUDY_TEXT is not set: the sentences of docs/study-events.toml are \
                 not compared with the study's text (skipped)"
            );
            return;
        };
        for e in &events {
            assert!(
                text.contains(&e.sentence),
                "not in the study: {}",
                e.sentence
            );
        }
    }
}
