//! Quasi-static roll-plane rollover thresholds (MODEL.md section 3, eqs 9-22). Under construction.
