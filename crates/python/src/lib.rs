//! # twistcar-python
//!
//! The native half of the Python package `twistcar` (the other half, the classes a user
//! imports, is `python/twistcar/`): one entry point, `run`, that runs the engine's command
//! line in this process — the same flags, the same one function from flags to the engine's
//! problem, the same outputs — with the GIL released, and raises `twistcar.TwistcarError`
//! with the engine's one-line message where the command line would exit with an error; and
//! `simulate_columns`, the same `simulate` returning its samples as one buffer of
//! floats instead of text (10^6 samples without a conversion per sample), and `sweep_rows`
//! likewise for a sweep's rows.
//!
//! Beside it, `shipped` (the shipped models' names) and `model_info` (what a model declares).
//! It owns the crossing between Python and Rust: argument conversion, the GIL, Ctrl-C,
//! exceptions. It must not know any command's flags nor any model: the Python classes build
//! the flags, `twistcar-cli` reads them.

#![warn(missing_docs)]

// The engine's exact algebra allocates a big integer per coefficient: mimalloc, as the binary
// has (docs/performance.md), for the Rust side only (Python keeps its own allocator).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyByteArray;
use std::sync::mpsc;
use std::time::Duration;

create_exception!(
    _twistcar,
    TwistcarError,
    PyException,
    "A failure the engine reports in one line: str(e) is the message, e.code 2 for bad input, 1 for failed work."
);

/// TwistcarError(message) with `.code` set.
fn engine_error(py: Python<'_>, message: String, code: u8) -> PyErr {
    let err = TwistcarError::new_err(message);
    // Setting an attribute on a fresh exception instance cannot fail short of memory exhaustion.
    let _ = err.value(py).setattr("code", code);
    err
}

/// What a job on the engine gave: its result, or its error line and exit code.
type Outcome<R> = Result<R, (String, u8)>;

/// Runs `job` on its own thread with the GIL released; every 50 ms the calling thread checks for
/// signals, so Ctrl-C raises KeyboardInterrupt at once (the abandoned job finishes in the
/// background and its result is dropped). A failure raises TwistcarError.
fn detached<R: Send + 'static>(
    py: Python<'_>,
    job: impl FnOnce() -> Result<R, twistcar_cli::CliError> + Send + 'static,
) -> PyResult<R> {
    let (send, receive) = mpsc::channel::<Outcome<R>>();
    std::thread::spawn(move || {
        // The receiver is gone only after Ctrl-C: nothing waits for this result any more.
        let _ = send.send(job().map_err(|e| (e.message, e.code)));
    });
    let mut receive = receive;
    loop {
        let (got, back) = py.detach(move || (receive.recv_timeout(Duration::from_millis(50)), receive));
        receive = back;
        match got {
            Ok(Ok(result)) => return Ok(result),
            Ok(Err((message, code))) => return Err(engine_error(py, message, code)),
            Err(mpsc::RecvTimeoutError::Timeout) => py.check_signals()?,
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(engine_error(
                    py,
                    "the engine stopped without a result (a panic: please report it)".into(),
                    1,
                ))
            }
        }
    }
}

/// The command line's arguments with its program name in front.
fn argv(args: Vec<String>) -> impl Iterator<Item = String> {
    std::iter::once("twistcar".to_string()).chain(args)
}

/// Runs `twistcar ARGS...` in this process and returns what it writes to standard output.
///
/// The GIL is released and Ctrl-C raises KeyboardInterrupt at once. A failure raises
/// TwistcarError: its text is the message the command line prints after "error: ", `.code` its
/// exit code.
#[pyfunction]
fn run(py: Python<'_>, args: Vec<String>) -> PyResult<String> {
    let out = detached(py, move || {
        let mut out = Vec::new();
        twistcar_cli::run(argv(args), &mut out).map(|()| out)
    })?;
    String::from_utf8(out).map_err(|e| engine_error(py, e.to_string(), 1))
}

/// Runs `twistcar simulate ARGS...` in this process and returns its samples as
/// `(names, data, rows, document)`: the column names, the values as native-endian float64 bytes
/// column after column (`rows` each: `numpy.frombuffer(data).reshape(len(names), rows)`), and
/// the JSON document without its samples. The numbers are the JSON's, bit for bit.
#[pyfunction]
fn simulate_columns(py: Python<'_>, args: Vec<String>) -> PyResult<(Vec<String>, Py<PyByteArray>, usize, String)> {
    let table = detached(py, move || twistcar_cli::simulate_columns(argv(args)))?;
    let bytes: Vec<u8> = table.values.iter().flat_map(|v| v.to_ne_bytes()).collect();
    Ok((table.names, PyByteArray::new(py, &bytes).unbind(), table.rows, table.document))
}

/// Runs `twistcar sweep ARGS...` in this process and returns `(columns, data)`: the column
/// names and the rows as native-endian float64 bytes, row after row
/// (`numpy.frombuffer(data).reshape(-1, len(columns))`), the numbers of its CSV.
#[pyfunction]
fn sweep_rows(py: Python<'_>, args: Vec<String>) -> PyResult<(Vec<String>, Py<PyByteArray>)> {
    let (columns, bytes) = detached(py, move || twistcar_cli::sweep_rows(argv(args)))?;
    Ok((columns, PyByteArray::new(py, &bytes).unbind()))
}

/// The names of the shipped models, the default vehicle first.
#[pyfunction]
fn shipped() -> Vec<&'static str> {
    twistcar_shipped::names().collect()
}

/// What a model declares, loaded as `--model` loads it (a shipped name or a path): its name,
/// description, parameters, shapes, defaults and domains (exact numbers as text), and the name
/// its series give the initial speed (`vx0`, or the paper's `v0` for a model of its form).
#[pyfunction]
fn model_info(py: Python<'_>, model: String) -> PyResult<Py<pyo3::types::PyDict>> {
    use pyo3::types::PyDict;
    let file = py.detach(move || twistcar_cli::load_model(&model)).map_err(|e| engine_error(py, e.message, e.code))?;
    let speed = twistcar_perturb::Problem::new(file.clone(), twistcar_perturb::Input::Angle, 1).speed_name();
    let d = PyDict::new(py);
    d.set_item("name", &file.name)?;
    d.set_item("description", &file.description)?;
    d.set_item("parameters", &file.parameters)?;
    d.set_item("shapes", &file.shapes)?;
    let defaults: Vec<(String, String)> = file.defaults.iter().map(|(k, v)| (k.clone(), v.to_string())).collect();
    d.set_item("defaults", defaults)?;
    let domains: Vec<String> = file.domains.iter().map(ToString::to_string).collect();
    d.set_item("domains", domains)?;
    d.set_item("speed", speed)?;
    Ok(d.unbind())
}

/// The native module `twistcar._twistcar`.
#[pymodule]
fn _twistcar(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_columns, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_rows, m)?)?;
    m.add_function(wrap_pyfunction!(shipped, m)?)?;
    m.add_function(wrap_pyfunction!(model_info, m)?)?;
    m.add("TwistcarError", m.py().get_type::<TwistcarError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
