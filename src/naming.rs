//! One naming rule for every name a user writes: module and test names in
//! specs, node names in edge lists and syndrome files.
//!
//! A name is 1 to [`MAX_NAME_CHARS`] characters, none of them whitespace, a
//! control character or `#` (which starts a comment in the line formats).
//! Module and test names may not contain `@` either, because node names are
//! `module@k`. The limit keeps every name printable on one line of a table
//! and keeps a hostile file from making a single name megabytes long.

/// Longest name accepted, in characters.
pub const MAX_NAME_CHARS: usize = 128;

/// What is wrong with a name, for an error message.
pub(crate) fn name_problem(name: &str, allow_at: bool) -> Option<String> {
    if name.is_empty() {
        return Some("the name is empty".into());
    }
    let count = name.chars().count();
    if count > MAX_NAME_CHARS {
        return Some(format!(
            "the name has {count} characters; at most {MAX_NAME_CHARS} are allowed"
        ));
    }
    if let Some(c) = name
        .chars()
        .find(|&c| c.is_whitespace() || c.is_control() || c == '#' || (!allow_at && c == '@'))
    {
        let shown = if c.is_whitespace() {
            format!("whitespace (U+{:04X})", c as u32)
        } else if c.is_control() {
            format!("a control character (U+{:04X})", c as u32)
        } else {
            format!("`{c}`")
        };
        return Some(format!("the name contains {shown}"));
    }
    None
}

/// The hint that goes with a refused name.
pub(crate) const NAME_HINT: &str = "names are 1 to 128 characters without whitespace, control characters or `#` (module and test names also without `@`); use letters, digits, `-`, `_` and `.`";

/// Shortens a token for an error message so a 50 MB line stays one screen.
pub(crate) fn clip(s: &str) -> String {
    const MAX: usize = 60;
    if s.chars().count() <= MAX {
        s.to_string()
    } else {
        let head: String = s.chars().take(MAX).collect();
        format!("{head}…")
    }
}
