//! Driftless control-affine models q̇ = G(q)v and their Pfaffian constraints (book ch. 2–3).
