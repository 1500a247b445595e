//! The set of visited states: fixed-width bitsets in one arena, found by open addressing.
//!
//! A state costs its words in the arena plus one `u32` slot, with no allocation per state, and a
//! lookup hashes the candidate's words once.

/// An empty slot.
const EMPTY: u32 = u32::MAX;

pub struct States {
    words: usize,
    arena: Vec<u64>,
    len: u32,
    /// State ids by hash; the length is a power of two, at most half full.
    slots: Vec<u32>,
}

/// A fast multiplicative hash over the words (states are not adversarial input).
fn hash(state: &[u64]) -> u64 {
    let mut h: u64 = 0x9e37_79b9_7f4a_7c15;
    for word in state {
        h = (h.rotate_left(5) ^ word).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    h ^ (h >> 29)
}

impl States {
    pub fn new(words: usize) -> States {
        States { words, arena: Vec::new(), len: 0, slots: vec![EMPTY; 1024] }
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
        let mut at = hash(state) as usize & mask;
        loop {
            match self.slots.get(at).copied() {
                Some(EMPTY) => {
                    let id = self.len;
                    self.len += 1;
                    self.arena.extend_from_slice(state);
                    if let Some(slot) = self.slots.get_mut(at) {
                        *slot = id;
                    }
                    return (id, true);
                }
                Some(id) if self.get(id) == state => return (id, false),
                Some(_) => at = (at + 1) & mask,
                None => return (EMPTY, false),
            }
        }
    }

    fn grow(&mut self) {
        let size = self.slots.len() * 2;
        let mut slots = vec![EMPTY; size];
        let mask = size - 1;
        for id in 0..self.len {
            let mut at = hash(self.get(id)) as usize & mask;
            while slots.get(at).is_some_and(|s| *s != EMPTY) {
                at = (at + 1) & mask;
            }
            if let Some(slot) = slots.get_mut(at) {
                *slot = id;
            }
        }
        self.slots = slots;
    }
}
