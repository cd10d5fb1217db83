//! Names as a figure prints them: a shape or parameter called by a Greek letter's name (`psi`,
//! `phi`, `alpha`) is drawn as the letter (ψ, φ, α), as a paper would write it.

/// The Greek letters by name, lower case.
const GREEK: [(&str, char); 24] = [
    ("alpha", 'α'),
    ("beta", 'β'),
    ("gamma", 'γ'),
    ("delta", 'δ'),
    ("epsilon", 'ε'),
    ("zeta", 'ζ'),
    ("eta", 'η'),
    ("theta", 'θ'),
    ("iota", 'ι'),
    ("kappa", 'κ'),
    ("lambda", 'λ'),
    ("mu", 'μ'),
    ("nu", 'ν'),
    ("xi", 'ξ'),
    ("omicron", 'ο'),
    ("pi", 'π'),
    ("rho", 'ρ'),
    ("sigma", 'σ'),
    ("tau", 'τ'),
    ("upsilon", 'υ'),
    ("phi", 'φ'),
    ("chi", 'χ'),
    ("psi", 'ψ'),
    ("omega", 'ω'),
];

/// `name` as a symbol: the Greek letter where `name` is one's name, else `name` unchanged.
pub fn symbol(name: &str) -> String {
    GREEK.iter().find(|(n, _)| *n == name).map_or_else(|| name.to_string(), |(_, c)| c.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greek_names_become_letters_and_others_stay() {
        assert_eq!(symbol("psi"), "ψ");
        assert_eq!(symbol("phi"), "φ");
        assert_eq!(symbol("wheel"), "wheel");
        assert_eq!(symbol("phi2"), "phi2");
    }
}
