//! The roll model: a validated ship turned into the coefficients of the roll equation
//! (method.md sections 1 and 3): displacement, inertia, GZ curves of both ships, damping, wave
//! excitation. One serialisable object feeds `capsize coefficients` and `summary.json`.
