//! Linear sloshing modal solver (MODEL.md section 4, `modal`). Under construction.
