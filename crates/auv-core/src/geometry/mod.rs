//! Rigid-body geometry (book ch. 1 and §3.1): rotation groups, rigid motions, Euler angles,
//! moving frames and left-invariant systems on Lie groups.
