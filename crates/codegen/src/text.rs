//! Indented line writing and doc-comment text shared by the emitters.

/// Accumulates lines with an indentation level.
pub struct Writer {
    out: String,
    level: usize,
    unit: &'static str,
}

impl Writer {
    pub fn new(unit: &'static str) -> Self {
        Self { out: String::new(), level: 0, unit }
    }
    /// One line at the current indentation (empty lines stay empty).
    pub fn line(&mut self, text: &str) {
        if !text.is_empty() {
            for _ in 0..self.level {
                self.out.push_str(self.unit);
            }
            self.out.push_str(text);
        }
        self.out.push('\n');
    }
    pub fn indent(&mut self) {
        self.level += 1;
    }
    pub fn dedent(&mut self) {
        self.level = self.level.saturating_sub(1);
    }
    pub fn finish(self) -> String {
        self.out
    }
}

/// The rows of an `align*` block (`x_{k}(t) &= … \\`) as plain `x_{k}(t) = …` lines.
pub fn doc_latex_lines(latex: &str) -> Vec<String> {
    latex
        .lines()
        .map(|l| l.trim().trim_end_matches("\\\\").trim().replacen(" &= ", " = ", 1))
        .filter(|l| !l.is_empty())
        .collect()
}
