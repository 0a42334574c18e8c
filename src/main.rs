//! The `capsize` binary: parse the command line, run the library, report errors with their
//! exit code (0 success, 1 input, 2 I/O or internal, 3 `check` deviation).

use std::alloc::{GlobalAlloc, Layout, System};

use clap::Parser;

/// The system allocator, but an allocation that fails ends the run with exit code 2 and a
/// message (docs/cli.md, "Exit codes") instead of Rust's abort (SIGABRT, exit 134). Output files
/// are only ever replaced by the final renames, so earlier results stay whole.
struct ExitOnOom;

// SAFETY: every method forwards to `System`; the failure path only writes to stderr and exits.
unsafe impl GlobalAlloc for ExitOnOom {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded with the caller's layout.
        let p = unsafe { System.alloc(layout) };
        if p.is_null() {
            out_of_memory(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded with the caller's layout.
        let p = unsafe { System.alloc_zeroed(layout) };
        if p.is_null() {
            out_of_memory(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded; `ptr` came from this allocator, i.e. from `System`.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: forwarded; `ptr` came from `System` with `layout`.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if p.is_null() {
            out_of_memory(new_size);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: ExitOnOom = ExitOnOom;

/// Say that memory ran out and exit 2, without allocating (the message is formatted into a
/// stack buffer and written with one `write`).
fn out_of_memory(size: usize) -> ! {
    let mut buf = [0u8; 256];
    let mut n = 0;
    let mut put = |b: &[u8]| {
        let m = b.len().min(buf.len() - n);
        buf[n..n + m].copy_from_slice(&b[..m]);
        n += m;
    };
    put(b"error: out of memory: could not allocate ");
    let mut digits = [0u8; 20];
    let mut i = digits.len();
    let mut v = size;
    loop {
        i -= 1;
        digits[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    put(&digits[i..]);
    put(b" bytes; no output was written (use a smaller `--grid`, fewer heights or realisations, or a lower `--max-memory-gb`)\n");
    #[cfg(unix)]
    // SAFETY: writing a stack buffer to fd 2, then `_exit`, both async-signal-safe and
    // allocation-free.
    unsafe {
        libc::write(2, buf.as_ptr().cast(), n);
        libc::_exit(2);
    }
    #[cfg(not(unix))]
    std::process::exit(2);
}

fn main() {
    let cli = match capsize::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // A wrong flag is wrong input: exit 1 (docs/cli.md), not clap's usage code 2.
            // `--help` and `--version` also arrive here, on stdout, with success.
            let code = if e.use_stderr() { 1 } else { 0 };
            let _ = e.print();
            std::process::exit(code);
        }
    };
    // Like other Unix filters, end quietly when the reader of stdout goes away
    // (`capsize basin ... | head -1`) instead of panicking in `println!`. Output files are
    // complete by the time anything is printed.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE at start-up, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // The first SIGINT or SIGTERM only raises a flag: computations stop within a fraction of a
    // second (it is polled inside every basin) and nothing is written, so an earlier run's
    // files stay whole; a second one exits at once.
    if let Err(e) = capsize::cli::progress::install_signal_handlers() {
        eprintln!("warning: cannot install the interrupt handler: {e}");
    }
    // `println!` panics when stdout cannot be written (`> /dev/full`, a closed pipe is SIGPIPE
    // above): that is an I/O failure, exit 2 with a message, not a panic (exit 101). The files
    // of the run are complete by the time anything is printed.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if stdout_failure(info.payload()).is_none() {
            default_hook(info);
        }
    }));
    let result = std::panic::catch_unwind(|| capsize::cli::run::run(cli));
    let result = match result {
        Ok(r) => r.and_then(|()| {
            use std::io::Write;
            std::io::stdout().flush().map_err(|e| capsize::Error::Io {
                action: "cannot write to",
                path: "standard output".into(),
                source: e,
            })
        }),
        Err(payload) => match stdout_failure(payload.as_ref()) {
            Some(msg) => {
                eprintln!("error: cannot write to standard output: {msg}");
                std::process::exit(2);
            }
            None => std::panic::resume_unwind(payload),
        },
    };
    if let Err(e) = result {
        // Printed with `Display`, not as an anyhow chain: every variant's message already ends
        // with its cause (an `Io` error shows the OS error), which a chain would print twice.
        eprintln!("error: {e}");
        let code = match e {
            // The shell convention: 128 + the signal number (130 SIGINT, 143 SIGTERM).
            capsize::Error::Interrupted | capsize::Error::InterruptedIn(_) => {
                capsize::cli::progress::interrupted_exit_code()
            }
            _ => e.exit_code(),
        };
        std::process::exit(code);
    }
}

/// The OS error of `println!`'s panic when stdout cannot be written, if that is the panic.
fn stdout_failure(payload: &(dyn std::any::Any + Send)) -> Option<String> {
    let text = payload
        .downcast_ref::<String>()
        .map(String::as_str)
        .or_else(|| payload.downcast_ref::<&str>().copied())?;
    text.strip_prefix("failed printing to stdout: ")
        .map(str::to_string)
}
