//! The IRS decision: evaluate a rule file on a problem member and decide each auxiliary object.
