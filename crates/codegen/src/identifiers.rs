//! Which names may become identifiers in generated code. A model file names its parameters
//! and shapes freely (`lambda` is a physicist's name and a Python keyword); the emitters use
//! them as arguments and function names as they are, so a name that is a keyword of a target
//! language, or one the evaluators use for their own locals, is refused with the reason rather
//! than emitted as code that does not compile.

use crate::ir::CodegenError;

/// Keywords (and reserved words) of Rust, C99 and Python 3.
const KEYWORDS: &[&str] = &[
    // Rust, strict and reserved.
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern", "false", "fn",
    "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return", "self", "static",
    "struct", "super", "trait", "true", "type", "unsafe", "use", "where", "while", "abstract", "become", "box", "do",
    "final", "macro", "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen",
    // C99 (and the math.h names the headers call).
    "auto", "case", "char", "default", "double", "float", "goto", "inline", "int", "long", "register", "restrict",
    "short", "signed", "sizeof", "switch", "typedef", "union", "unsigned", "void", "volatile", "sin", "cos", "exp",
    "pow", "fabs", "isfinite", // Python.
    "and", "assert", "class", "def", "del", "elif", "except", "finally", "from", "global", "import", "is", "lambda",
    "nonlocal", "not", "or", "pass", "raise", "with", "None", "True", "False",
];

/// Locals and module names the emitted evaluators and coefficient functions use.
const EVALUATOR_NAMES: &[&str] = &[
    "c",
    "t",
    "eps",
    "tp",
    "cn",
    "sn",
    "s",
    "s1",
    "c1",
    "c2",
    "x",
    "p",
    "pe",
    "h",
    "hi",
    "z",
    "e",
    "f",
    "acc",
    "values",
    "ok",
    "bad",
    "math",
    "numpy",
    "np",
    "inv_f",
    "args",
    "split",
    "two_prod",
    "two_sum",
    "dd_step",
    "dd_mul",
    "result",
    "coefficients",
    "Coefficients",
    "DomainError",
    "ORDER",
    "PHI0",
    "NAMES",
    "COEFFICIENTS",
];

/// Whether `name` is generated-code-safe among `parameters` (the others it must not shadow).
pub fn check(name: &str, parameters: &[String]) -> Result<(), CodegenError> {
    let refuse = |why: String| {
        Err(CodegenError(format!(
            "the name '{name}' cannot be used in generated code: {why}; rename it in the model file"
        )))
    };
    let ascii_identifier = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !ascii_identifier {
        return refuse("it is not an ASCII identifier starting with a letter".into());
    }
    if KEYWORDS.contains(&name) {
        return refuse("it is a keyword or library name of Rust, C or Python".into());
    }
    if EVALUATOR_NAMES.contains(&name) || generated_local(name) {
        return refuse("the generated evaluators use it for their own values".into());
    }
    // x_k is the evaluators' name for the power x^k of a parameter x.
    if let Some((base, power)) = name.rsplit_once('_') {
        if !power.is_empty() && power.bytes().all(|b| b.is_ascii_digit()) && parameters.iter().any(|p| p == base) {
            return refuse(format!("it is how the generated code names a power of the parameter '{base}'"));
        }
    }
    Ok(())
}

/// f3, f3_2, inv_f3, inv_f3_2 (factor values and their powers), x0, x1 (exponentials), e2 (ε-orders).
fn generated_local(name: &str) -> bool {
    let numbered = |prefix: &str| {
        name.strip_prefix(prefix).is_some_and(|rest| {
            let mut parts = rest.splitn(2, '_');
            let index = parts.next().unwrap_or("");
            !index.is_empty()
                && index.bytes().all(|b| b.is_ascii_digit())
                && parts.next().is_none_or(|e| !e.is_empty() && e.bytes().all(|b| b.is_ascii_digit()))
        })
    };
    ["f", "inv_f", "x", "e", "tp", "cn", "sn"].iter().any(|p| numbered(p))
}

#[cfg(test)]
mod tests {
    use super::check;

    #[test]
    fn physicists_names_pass_and_code_names_are_refused_with_the_reason() {
        let params: Vec<String> = ["alpha", "beta", "v0"].map(String::from).to_vec();
        for ok in ["alpha", "beta", "v0", "vx0", "m_b", "J_f", "phi", "psi", "kappa"] {
            assert!(check(ok, &params).is_ok(), "{ok}");
        }
        for (bad, why) in [
            ("lambda", "keyword"),
            ("type", "keyword"),
            ("double", "keyword"),
            ("f3", "own values"),
            ("inv_f2_3", "own values"),
            ("x0", "own values"),
            ("eps", "own values"),
            ("alpha_2", "power of the parameter 'alpha'"),
            ("_a", "ASCII identifier"),
        ] {
            let e = check(bad, &params).unwrap_err().0;
            assert!(e.contains(why) && e.contains(&format!("'{bad}'")), "{bad}: {e}");
        }
    }
}
