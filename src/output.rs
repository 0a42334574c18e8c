//! Writing results: every file is built in memory and written atomically (temporary file in the
//! same directory, flush, sync, rename), so a failed run leaves earlier results whole.
