//! The command line (clap): subcommands, flags and their help text.
