//! Grounding a domain and a problem member into a ground task.
