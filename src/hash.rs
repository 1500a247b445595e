//! Hash maps for lookups by name on hot paths: a fast hasher with a fixed seed.
//!
//! The standard `HashMap` hashes with SipHash, which is built to resist hash flooding from a
//! remote party; irs hashes names it has just read from local files, and SipHash was the largest
//! single cost of interning names while lowering 10,000 rules. foldhash (already in the build as
//! a dependency of hashbrown) is several times faster. The seed is fixed, not random per
//! process, so that nothing can depend on a varying order; irs still never iterates these maps
//! where the order reaches an output.

/// A hash map keyed by names or ids, for lookups only.
pub type Map<K, V> = std::collections::HashMap<K, V, foldhash::fast::FixedState>;
