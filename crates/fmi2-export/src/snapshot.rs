//! FMU states: in-memory snapshots and their serialised form.
//!
//! The serialised form is self-checking, so that a truncated, corrupted or foreign buffer gives
//! fmi2Error instead of a silently wrong state:
//!
//! | bytes        | content                                                  |
//! |--------------|----------------------------------------------------------|
//! | 8            | magic `b"RSFMU2ST"`                                      |
//! | 4            | format version, little endian                            |
//! | 4 + n        | length and bytes of the FMU's GUID                       |
//! | 8 + m        | length and bytes of the payload (JSON of the snapshot)   |
//! | 4            | CRC-32 of everything before it                           |
//!
//! JSON keeps the payload readable when someone has to debug a saved state; floats round-trip
//! exactly (serde_json with `float_roundtrip`).

use crate::lifecycle::LifeCycle;
use crate::model::Experiment;
use serde::{Deserialize, Serialize};

const MAGIC: &[u8; 8] = b"RSFMU2ST";
/// Bumped whenever the layout of [`Snapshot`] or of a model's state changes incompatibly.
pub const FORMAT_VERSION: u32 = 1;

/// Everything an FMU state restores: the model and the instance's own bookkeeping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub model: M,
    pub state: LifeCycle,
    pub time: f64,
    pub experiment: Experiment,
    pub terminated: bool,
}

/// Serialises a snapshot of the FMU with `guid`.
pub fn serialize<M: Serialize>(snapshot: &Snapshot<M>, guid: &str) -> Result<Vec<u8>, String> {
    let payload =
        serde_json::to_vec(snapshot).map_err(|e| format!("cannot serialise the FMU state: {e}"))?;
    let mut bytes = Vec::with_capacity(MAGIC.len() + 4 + 4 + guid.len() + 8 + payload.len() + 4);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    bytes.extend_from_slice(guid.as_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&payload);
    let checksum = crc32fast::hash(&bytes);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    Ok(bytes)
}

/// Reads a serialised snapshot, checking that it is whole, unchanged and of this FMU.
pub fn deserialize<M: serde::de::DeserializeOwned>(
    bytes: &[u8],
    guid: &str,
) -> Result<Snapshot<M>, String> {
    let mut reader = Reader { bytes, position: 0 };
    if reader.take(MAGIC.len())? != MAGIC {
        return Err(
            "the buffer is not a serialised FMU state of this export layer (wrong magic)".into(),
        );
    }
    let version = u32::from_le_bytes(reader.array()?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "the serialised FMU state has format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_length = u32::from_le_bytes(reader.array()?) as usize;
    let stored_guid = reader.take(guid_length)?;
    if stored_guid != guid.as_bytes() {
        return Err(format!(
            "the serialised FMU state belongs to the FMU with GUID {}, not to this one ({guid})",
            String::from_utf8_lossy(stored_guid)
        ));
    }
    let payload_length = u64::from_le_bytes(reader.array()?);
    let payload_length =
        usize::try_from(payload_length).map_err(|_| "payload length out of range".to_string())?;
    let payload = reader.take(payload_length)?;
    let body_end = reader.position;
    let checksum = u32::from_le_bytes(reader.array()?);
    if reader.position != bytes.len() {
        return Err(format!(
            "the serialised FMU state has {} bytes after its end",
            bytes.len() - reader.position
        ));
    }
    if crc32fast::hash(&bytes[..body_end]) != checksum {
        return Err("the serialised FMU state is corrupt (checksum mismatch)".into());
    }
    serde_json::from_slice(payload)
        .map_err(|e| format!("the serialised FMU state does not fit this model: {e}"))
}

struct Reader<'a> {
    bytes: &'a [u8],
    position: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, length: usize) -> Result<&'a [u8], String> {
        let end = self
            .position
            .checked_add(length)
            .filter(|&end| end <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "the serialised FMU state is truncated ({} bytes)",
                    self.bytes.len()
                )
            })?;
        let slice = &self.bytes[self.position..end];
        self.position = end;
        Ok(slice)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let slice = self.take(N)?;
        let mut array = [0; N];
        array.copy_from_slice(slice);
        Ok(array)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Snapshot<Vec<f64>> {
        Snapshot {
            model: vec![0.1, -2.5e-300, std::f64::consts::PI],
            state: LifeCycle::StepComplete,
            time: 12.3,
            experiment: Experiment::default(),
            terminated: false,
        }
    }

    #[test]
    fn round_trip_is_exact() {
        let bytes = serialize(&sample(), "{g}").unwrap();
        let back: Snapshot<Vec<f64>> = deserialize(&bytes, "{g}").unwrap();
        assert_eq!(back, sample());
    }

    #[test]
    fn every_single_bit_flip_is_detected() {
        let bytes = serialize(&sample(), "{g}").unwrap();
        for i in 0..bytes.len() {
            for bit in 0..8 {
                let mut corrupt = bytes.clone();
                corrupt[i] ^= 1 << bit;
                assert!(
                    deserialize::<Vec<f64>>(&corrupt, "{g}").is_err(),
                    "byte {i} bit {bit}"
                );
            }
        }
    }

    #[test]
    fn truncation_foreign_guid_and_garbage_are_errors() {
        let bytes = serialize(&sample(), "{g}").unwrap();
        for length in 0..bytes.len() {
            assert!(deserialize::<Vec<f64>>(&bytes[..length], "{g}").is_err());
        }
        let error = deserialize::<Vec<f64>>(&bytes, "{other}").unwrap_err();
        assert!(error.contains("GUID"), "{error}");
        assert!(deserialize::<Vec<f64>>(b"not a state at all", "{g}").is_err());
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(deserialize::<Vec<f64>>(&longer, "{g}").is_err());
    }
}
