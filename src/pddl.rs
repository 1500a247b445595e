//! PDDL import: the supported subset of PDDL domains and problems, lowered to our AST.
