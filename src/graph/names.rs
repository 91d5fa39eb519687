//! Node names held as one buffer.

use std::fmt;
use std::ops::Index;

/// The names of a graph's nodes, indexed by node, held as one text buffer
/// and the end of each name in it: a million-execution window's names
/// take about 26 MB this way against about 48 MB as separate strings (a
/// `String` header and an allocation each), and unrolling writes them
/// without an allocation per name.
#[derive(Clone, Default, PartialEq, Eq)]
pub struct Names {
    text: String,
    /// Name `i` is `text[ends[i - 1]..ends[i]]` (from 0 for the first).
    ends: Vec<usize>,
}

impl Names {
    /// No names, with room for `n` names of `bytes` bytes in all.
    pub fn with_capacity(n: usize, bytes: usize) -> Self {
        Names {
            text: String::with_capacity(bytes),
            ends: Vec::with_capacity(n),
        }
    }

    /// Appends a name.
    pub fn push(&mut self, name: &str) {
        self.text.push_str(name);
        self.ends.push(self.text.len());
    }

    /// Appends the name made of `parts`, written one after the other.
    pub fn push_parts(&mut self, parts: &[&str]) {
        for p in parts {
            self.text.push_str(p);
        }
        self.ends.push(self.text.len());
    }

    /// How many names.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// The bytes of every name together.
    pub fn text_len(&self) -> usize {
        self.text.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// Name `i`, if there is one.
    pub fn get(&self, i: usize) -> Option<&str> {
        let end = *self.ends.get(i)?;
        let start = if i == 0 { 0 } else { self.ends[i - 1] };
        Some(&self.text[start..end])
    }

    /// The names in node order.
    pub fn iter(&self) -> Iter<'_> {
        Iter {
            names: self,
            front: 0,
            back: self.len(),
        }
    }

    /// The names as separate strings.
    pub fn to_vec(&self) -> Vec<String> {
        self.iter().map(str::to_string).collect()
    }

    /// Frees the room left over from building.
    pub fn shrink_to_fit(&mut self) {
        self.text.shrink_to_fit();
        self.ends.shrink_to_fit();
    }
}

impl Index<usize> for Names {
    type Output = str;

    /// Name `i`; panics past the end, as a slice does.
    fn index(&self, i: usize) -> &str {
        match self.get(i) {
            Some(s) => s,
            None => panic!("name {i} of {}", self.len()),
        }
    }
}

impl fmt::Debug for Names {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl<S: AsRef<str>> FromIterator<S> for Names {
    fn from_iter<I: IntoIterator<Item = S>>(iter: I) -> Self {
        let mut names = Names::default();
        for s in iter {
            names.push(s.as_ref());
        }
        names
    }
}

impl From<Vec<String>> for Names {
    fn from(v: Vec<String>) -> Self {
        let bytes = v.iter().map(String::len).sum();
        let mut names = Names::with_capacity(v.len(), bytes);
        for s in &v {
            names.push(s);
        }
        names
    }
}

impl<'a> IntoIterator for &'a Names {
    type Item = &'a str;
    type IntoIter = Iter<'a>;
    fn into_iter(self) -> Iter<'a> {
        self.iter()
    }
}

/// The names in node order ([`Names::iter`]).
#[derive(Clone, Debug)]
pub struct Iter<'a> {
    names: &'a Names,
    front: usize,
    back: usize,
}

impl<'a> Iterator for Iter<'a> {
    type Item = &'a str;
    fn next(&mut self) -> Option<&'a str> {
        if self.front == self.back {
            return None;
        }
        self.front += 1;
        self.names.get(self.front - 1)
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.back - self.front;
        (n, Some(n))
    }
}

impl DoubleEndedIterator for Iter<'_> {
    fn next_back(&mut self) -> Option<Self::Item> {
        if self.front == self.back {
            return None;
        }
        self.back -= 1;
        self.names.get(self.back)
    }
}

impl ExactSizeIterator for Iter<'_> {}

#[cfg(test)]
mod tests {
    use crate::graph::names::Names;
    use proptest::prelude::*;

    proptest! {
        /// The buffer gives back exactly the names pushed, by index, in
        /// both directions and as strings (empty names included).
        #[test]
        fn names_come_back_as_pushed(v in proptest::collection::vec("[a-z@0-9é]{0,6}", 0..40)) {
            let names = Names::from(v.clone());
            prop_assert_eq!(names.len(), v.len());
            prop_assert_eq!(names.to_vec(), v.clone());
            for (i, s) in v.iter().enumerate() {
                prop_assert_eq!(&names[i], s.as_str());
                prop_assert_eq!(names.get(i), Some(s.as_str()));
            }
            prop_assert_eq!(names.get(v.len()), None);
            let back: Vec<&str> = names.iter().rev().collect();
            let want: Vec<&str> = v.iter().rev().map(String::as_str).collect();
            prop_assert_eq!(back, want);
            prop_assert_eq!(names.iter().len(), v.len());
            let parts: Names = v.iter().map(|s| s.as_str()).collect();
            prop_assert_eq!(parts, names);
        }
    }

    #[test]
    fn a_name_in_parts_is_one_name() {
        let mut n = Names::default();
        n.push_parts(&["camera", "@", "12"]);
        n.push("lidar@0");
        assert_eq!(n.to_vec(), ["camera@12", "lidar@0"]);
    }
}
