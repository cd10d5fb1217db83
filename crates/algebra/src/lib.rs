//! # twistcar-algebra (placeholder until the algebra issue lands)
