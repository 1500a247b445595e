//! Dataset exports (being written).
