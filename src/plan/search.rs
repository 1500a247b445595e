//! Forward state-space search over a ground task.
