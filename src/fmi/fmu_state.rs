//! FMU state: an owned copy of everything an instance is, and its serialized form.
//!
//! The byte format is explicit and pointer-free, so a state saved in one process restores in
//! another. Layout (all integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `HPFMUST\0` |
//! | 4 | format version ([`FORMAT_VERSION`]) |
//! | 2 + n | length and bytes of the model's GUID |
//! | 8 | payload length |
//! | payload | postcard encoding of [`Snapshot`] |
//! | 4 | CRC-32 of all preceding bytes |
//!
//! Decoding rejects a wrong magic, version, GUID, length or checksum before it looks at the
//! payload, and the layer then range-checks every variable of the decoded model.

use super::error::Failure;
use super::model::FmuModel;
use super::state_machine::FmiState;
use serde::{Deserialize, Serialize};
use std::collections::hash_map::DefaultHasher;
use std::collections::HashMap;
use std::hash::BuildHasherDefault;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

const MAGIC: &[u8; 8] = b"HPFMUST\0";
/// Bump when the payload layout of any model changes; older blobs are then refused.
pub const FORMAT_VERSION: u32 = 5;

/// Everything an instance is, minus its host-side identity (logger, name).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub state: FmiState,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub model: M,
}

impl<M: FmuModel> Snapshot<M> {
    pub fn encode(&self) -> Result<Vec<u8>, String> {
        let payload =
            postcard::to_stdvec(self).map_err(|e| format!("cannot encode the FMU state: {e}"))?;
        let guid = M::GUID.as_bytes();
        let mut out = Vec::with_capacity(8 + 4 + 2 + guid.len() + 8 + payload.len() + 4);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
        out.extend_from_slice(guid);
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        let crc = crc32fast::hash(&out);
        out.extend_from_slice(&crc.to_le_bytes());
        Ok(out)
    }

    pub fn decode(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader { bytes, at: 0 };
        if r.take(8)? != MAGIC {
            return Err("not a hydro-pismc FMU state (bad magic)".into());
        }
        let version = u32::from_le_bytes(r.array()?);
        if version != FORMAT_VERSION {
            return Err(format!(
                "FMU state format version {version} is not supported (this binary reads {FORMAT_VERSION})"
            ));
        }
        let guid_len = u16::from_le_bytes(r.array()?) as usize;
        let guid = r.take(guid_len)?;
        if guid != M::GUID.as_bytes() {
            return Err(format!(
                "FMU state belongs to another model (GUID {}, expected {} of {})",
                String::from_utf8_lossy(guid),
                M::GUID,
                M::MODEL_IDENTIFIER
            ));
        }
        let payload_len = u64::from_le_bytes(r.array()?);
        let payload_len = usize::try_from(payload_len)
            .map_err(|_| "FMU state payload length overflows".to_string())?;
        let payload = r.take(payload_len)?;
        let body_len = r.at;
        let crc = u32::from_le_bytes(r.array()?);
        if r.at != bytes.len() {
            return Err(format!(
                "FMU state has {} trailing bytes",
                bytes.len() - r.at
            ));
        }
        if crc32fast::hash(&bytes[..body_len]) != crc {
            return Err("FMU state checksum mismatch (corrupted)".into());
        }
        let (snapshot, rest): (Self, &[u8]) = postcard::take_from_bytes(payload)
            .map_err(|e| format!("FMU state payload does not decode: {e}"))?;
        if !rest.is_empty() {
            return Err("FMU state payload has trailing bytes".into());
        }
        Ok(snapshot)
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "FMU state is truncated ({} bytes, needs at least {})",
                    self.bytes.len(),
                    self.at.saturating_add(n)
                )
            })?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
}

/// The FMU states an instance handed out and has not freed, by token. A token is what the host
/// holds as `fmi2FMUstate`; lookups are O(1) and never dereference a caller's pointer.
pub struct States<M> {
    /// Keyed by our own tokens, hashed without std's random seed (which on Windows would import
    /// bcryptprimitives.dll; see `registry::unpredictable`).
    by_token: HashMap<u64, Snapshot<M>, BuildHasherDefault<DefaultHasher>>,
}

impl<M> Default for States<M> {
    fn default() -> Self {
        States {
            by_token: HashMap::default(),
        }
    }
}

/// Tokens come from one counter per library, starting at a random base, so a state of another
/// instance (or of another library) is not found by accident.
fn next_token() -> u64 {
    static NEXT: OnceLock<AtomicU64> = OnceLock::new();
    let next = NEXT.get_or_init(|| {
        // Below 2^62, so the counter never wraps to 0 in practice.
        AtomicU64::new((super::registry::unpredictable(&NEXT as *const _ as usize) >> 2) | 1)
    });
    next.fetch_add(1, Ordering::Relaxed)
}

impl<M> States<M> {
    /// Keeps `snapshot` under `existing` (a state this instance owns, overwritten) or a new
    /// token, and returns the token.
    pub fn store(
        &mut self,
        existing: Option<u64>,
        snapshot: Snapshot<M>,
        function: &str,
    ) -> Result<u64, Failure> {
        let token = match existing {
            Some(t) => {
                self.get(t, function)?;
                t
            }
            None => next_token(),
        };
        self.by_token.insert(token, snapshot);
        Ok(token)
    }

    pub fn get(&self, token: u64, function: &str) -> Result<&Snapshot<M>, Failure> {
        if token == 0 {
            return Err(Failure::error(format!("{function}: FMUstate is NULL")));
        }
        self.by_token.get(&token).ok_or_else(|| {
            Failure::error(format!(
                "{function}: FMUstate {token:#x} was not created by this instance (or was freed)"
            ))
        })
    }

    pub fn free(&mut self, token: u64, function: &str) -> Result<(), Failure> {
        self.get(token, function)?;
        self.by_token.remove(&token);
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.by_token.len()
    }

    pub fn is_empty(&self) -> bool {
        self.by_token.is_empty()
    }
}
