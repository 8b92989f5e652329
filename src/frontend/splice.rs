//! Text splicing with a span map.
//!
//! naga is given the student's own text with small edits spliced in, never a re-printed
//! AST: the student's lines stay where they were, and every byte of the generated text
//! knows where it came from, so an error naga reports maps back to the student's file.

use std::ops::Range;

/// Where a piece of generated text came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// Copied unchanged from the original text, starting at this byte offset there.
    Original(usize),
    /// Written by shadergrade in place of (or next to) this range of the original text,
    /// for example `samplerCube(env, _sg_env_sampler)` for the student's `env`.
    Rewrite(Range<usize>),
    /// Written by shadergrade with no counterpart in the original text.
    Synthetic,
}

/// Where a range of generated text lands in the original.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Mapped {
    Original(Range<usize>),
    Synthetic,
}

#[derive(Clone, Debug)]
struct Edit {
    range: Range<usize>,
    pieces: Vec<(String, Origin)>,
    sequence: usize,
}

/// Two edits touched overlapping text: a bug in the rewriter, never the student's fault.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("overlapping edits at bytes {first:?} and {second:?}")]
pub struct SpliceConflict {
    pub first: Range<usize>,
    pub second: Range<usize>,
}

/// Collects edits against one original text.
#[derive(Debug)]
pub struct Splicer<'a> {
    original: &'a str,
    edits: Vec<Edit>,
}

impl<'a> Splicer<'a> {
    pub fn new(original: &'a str) -> Self {
        Splicer {
            original,
            edits: Vec::new(),
        }
    }

    /// Replaces `range` of the original with pieces of text, each with its own origin.
    pub fn replace_pieces(&mut self, range: Range<usize>, pieces: Vec<(String, Origin)>) {
        let sequence = self.edits.len();
        self.edits.push(Edit {
            range,
            pieces,
            sequence,
        });
    }

    /// Replaces `range` with text that stands for that same range of the original.
    pub fn rewrite(&mut self, range: Range<usize>, text: impl Into<String>) {
        let origin = Origin::Rewrite(range.clone());
        self.replace_pieces(range, vec![(text.into(), origin)]);
    }

    /// Inserts text at `at`; `origin` says what it stands for.
    pub fn insert(&mut self, at: usize, text: impl Into<String>, origin: Origin) {
        self.replace_pieces(at..at, vec![(text.into(), origin)]);
    }

    /// Removes `range`, keeping its line breaks so that later lines keep their numbers in
    /// the generated text too (which makes the generated text easy to compare by eye).
    pub fn delete(&mut self, range: Range<usize>) {
        let kept: String = self.original[range.clone()]
            .chars()
            .filter(|&c| c == '\n')
            .collect();
        let origin = Origin::Rewrite(range.clone());
        self.replace_pieces(range, vec![(kept, origin)]);
    }

    /// Applies every edit and returns the generated text with its span map.
    pub fn finish(mut self) -> Result<Spliced, SpliceConflict> {
        self.edits
            .sort_by_key(|e| (e.range.start, e.range.end, e.sequence));
        let mut text = String::with_capacity(self.original.len() + 256);
        let mut segments = Vec::new();
        let mut cursor = 0usize;
        let mut previous: Option<Range<usize>> = None;
        for edit in self.edits {
            if edit.range.start < cursor {
                return Err(SpliceConflict {
                    first: previous.unwrap_or(0..0),
                    second: edit.range,
                });
            }
            push_segment(
                &mut text,
                &mut segments,
                &self.original[cursor..edit.range.start],
                Origin::Original(cursor),
            );
            for (piece, origin) in edit.pieces {
                push_segment(&mut text, &mut segments, &piece, origin);
            }
            cursor = edit.range.end;
            previous = Some(edit.range);
        }
        push_segment(
            &mut text,
            &mut segments,
            &self.original[cursor..],
            Origin::Original(cursor),
        );
        Ok(Spliced { text, segments })
    }
}

fn push_segment(text: &mut String, segments: &mut Vec<Segment>, piece: &str, origin: Origin) {
    if piece.is_empty() {
        return;
    }
    let start = text.len();
    text.push_str(piece);
    segments.push(Segment {
        generated: start..text.len(),
        origin,
    });
}

#[derive(Clone, Debug)]
struct Segment {
    generated: Range<usize>,
    origin: Origin,
}

/// The generated text and the map back to the original.
#[derive(Clone, Debug)]
pub struct Spliced {
    pub text: String,
    segments: Vec<Segment>,
}

impl Spliced {
    /// Maps one byte offset of the generated text to the original, if it has a counterpart.
    fn map_offset(&self, offset: usize, is_end: bool) -> Option<usize> {
        // An end offset belongs to the segment that holds the byte just before it.
        let probe = if is_end {
            offset.saturating_sub(1)
        } else {
            offset
        };
        let index = self
            .segments
            .partition_point(|s| s.generated.end <= probe)
            .min(self.segments.len().checked_sub(1)?);
        let segment = &self.segments[index];
        match &segment.origin {
            Origin::Original(start) => {
                let within = probe.saturating_sub(segment.generated.start);
                Some(start + within + usize::from(is_end))
            }
            Origin::Rewrite(range) => Some(if is_end { range.end } else { range.start }),
            Origin::Synthetic => None,
        }
    }

    /// Maps a range of the generated text (a naga span) to the original text.
    pub fn to_original(&self, generated: Range<usize>) -> Mapped {
        let start = self.map_offset(generated.start, false);
        let end = self.map_offset(generated.end.max(generated.start + 1), true);
        match (start, end) {
            (Some(s), Some(e)) if s <= e => Mapped::Original(s..e),
            (Some(s), Some(_)) => Mapped::Original(s..s + 1),
            (Some(s), None) => Mapped::Original(s..s + 1),
            (None, Some(e)) => Mapped::Original(e.saturating_sub(1)..e),
            (None, None) => Mapped::Synthetic,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn untouched_text_maps_to_itself() {
        let spliced = Splicer::new("void main() {}").finish().unwrap();
        assert_eq!(spliced.text, "void main() {}");
        assert_eq!(spliced.to_original(5..9), Mapped::Original(5..9));
    }

    #[test]
    fn spans_after_an_edit_shift_back() {
        let original = "#version 330 core\nfloat x = y;\n";
        let mut splicer = Splicer::new(original);
        splicer.rewrite(9..12, "450");
        splicer.insert(18, "int z;\n", Origin::Synthetic);
        let spliced = splicer.finish().unwrap();
        assert_eq!(spliced.text, "#version 450 core\nint z;\nfloat x = y;\n");
        let y = spliced.text.find('y').unwrap();
        assert_eq!(spliced.to_original(y..y + 1), Mapped::Original(28..29));
        let z = spliced.text.find('z').unwrap();
        assert_eq!(spliced.to_original(z..z + 1), Mapped::Synthetic);
        assert_eq!(spliced.to_original(9..12), Mapped::Original(9..12));
    }

    #[test]
    fn a_rewrite_maps_to_the_token_it_replaced() {
        let original = "texture(env, d)";
        let mut splicer = Splicer::new(original);
        splicer.rewrite(8..11, "samplerCube(env, _sg_env_sampler)");
        let spliced = splicer.finish().unwrap();
        assert_eq!(spliced.to_original(8..20), Mapped::Original(8..11));
        // A span from the call's start to past the rewrite covers the original call.
        assert_eq!(
            spliced.to_original(0..spliced.text.len()),
            Mapped::Original(0..15)
        );
    }

    #[test]
    fn deletions_keep_line_breaks_and_overlaps_are_refused() {
        let mut splicer = Splicer::new("a\nb\nc");
        splicer.delete(0..3);
        assert_eq!(splicer.finish().unwrap().text, "\n\nc");
        let mut splicer = Splicer::new("abcdef");
        splicer.rewrite(0..3, "x");
        splicer.rewrite(2..4, "y");
        assert!(splicer.finish().is_err());
    }
}
