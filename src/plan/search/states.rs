//! The set of visited states: fixed-width bitsets in one arena, found by open addressing.
//!
//! A state costs its words in the arena plus one `u64` slot, with no allocation per state. A
//! lookup hashes the candidate's words once; each slot keeps the upper half of its state's hash
//! beside the id, so probing past other states compares one integer instead of whole bitsets
//! (comparing bitsets was half of breadth-first search's time on the five-glass pouring tasks).

/// An empty slot.
const EMPTY: u64 = u64::MAX;

pub struct States {
    words: usize,
    arena: Vec<u64>,
    len: u32,
    /// `hash's upper 32 bits << 32 | id` by hash; the length is a power of two, at most half full.
    slots: Vec<u64>,
}

/// A multiplicative hash over the words, finished with splitmix64's mixer so that every bit of
/// every word reaches the low bits that pick the slot (states are not adversarial input).
fn hash(state: &[u64]) -> u64 {
    let mut h: u64 = 0x9e37_79b9_7f4a_7c15;
    for word in state {
        h = (h.rotate_left(5) ^ word).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    h ^= h >> 30;
    h = h.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    h ^= h >> 27;
    h = h.wrapping_mul(0x94d0_49bb_1331_11eb);
    h ^ (h >> 31)
}

fn slot(hash: u64, id: u32) -> u64 {
    (hash & 0xffff_ffff_0000_0000) | u64::from(id)
}

impl States {
    pub fn new(words: usize) -> States {
        States { words, arena: Vec::new(), len: 0, slots: vec![EMPTY; 1024] }
    }

    /// The counted bytes of the set: the arena's words and the slot table.
    pub fn bytes(&self) -> u64 {
        ((self.arena.len() + self.slots.len()) * size_of::<u64>()) as u64
    }

    /// The words of state `id` (empty for an unknown id).
    pub fn get(&self, id: u32) -> &[u64] {
        let start = id as usize * self.words;
        self.arena.get(start..start + self.words).unwrap_or_default()
    }

    /// Adds the state unless it is present; returns its id and whether it is new.
    pub fn insert(&mut self, state: &[u64]) -> (u32, bool) {
        if (self.len as usize + 1) * 2 > self.slots.len() {
            self.grow();
        }
        let mask = self.slots.len() - 1;
        let hash = hash(state);
        let tag = hash & 0xffff_ffff_0000_0000;
        let mut at = hash as usize & mask;
        loop {
            match self.slots.get(at).copied() {
                Some(EMPTY) => {
                    let id = self.len;
                    self.len += 1;
                    self.arena.extend_from_slice(state);
                    if let Some(entry) = self.slots.get_mut(at) {
                        *entry = slot(hash, id);
                    }
                    return (id, true);
                }
                Some(entry) if entry & 0xffff_ffff_0000_0000 == tag && self.get(entry as u32) == state => {
                    return (entry as u32, false);
                }
                Some(_) => at = (at + 1) & mask,
                None => return (u32::MAX, false),
            }
        }
    }

    fn grow(&mut self) {
        let size = self.slots.len() * 2;
        let mut slots = vec![EMPTY; size];
        let mask = size - 1;
        for id in 0..self.len {
            let hash = hash(self.get(id));
            let mut at = hash as usize & mask;
            while slots.get(at).is_some_and(|s| *s != EMPTY) {
                at = (at + 1) & mask;
            }
            if let Some(entry) = slots.get_mut(at) {
                *entry = slot(hash, id);
            }
        }
        self.slots = slots;
    }
}
