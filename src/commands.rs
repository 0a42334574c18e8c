//! One `run` per subcommand: load, validate, compute, write.
