//! The plan validator: replays a plan against the lifted domain semantics.
