//! Undo and redo: an [`Editor`] keeps the document and the versions before each edit.

use super::document::{Document, EditError};

/// How many versions undo keeps.
pub const UNDO_DEPTH: usize = 200;

/// A document with its undo and redo history.
#[derive(Clone, Debug)]
pub struct Editor {
    doc: Document,
    undo: Vec<Document>,
    redo: Vec<Document>,
}

impl Editor {
    /// An editor over `doc`, with no history.
    pub fn new(doc: Document) -> Self {
        Editor {
            doc,
            undo: Vec::new(),
            redo: Vec::new(),
        }
    }

    /// An editor over `doc` with a kept history (the versions before, oldest first, and the
    /// undone ones, the next redo last), as [`history`](Self::history) gave it; at most
    /// [`UNDO_DEPTH`] steps each way are kept.
    pub fn with_history(doc: Document, mut undo: Vec<Document>, mut redo: Vec<Document>) -> Self {
        undo.drain(..undo.len().saturating_sub(UNDO_DEPTH));
        redo.drain(..redo.len().saturating_sub(UNDO_DEPTH));
        Editor { doc, undo, redo }
    }

    /// The history: the versions undo restores (the next one last) and those redo restores
    /// (the next one last).
    pub fn history(&self) -> (&[Document], &[Document]) {
        (&self.undo, &self.redo)
    }

    /// The document.
    pub fn doc(&self) -> &Document {
        &self.doc
    }

    /// Applies edit `f`: on success, the version before it can be restored by [`undo`](Self::undo)
    /// (an edit that changed nothing leaves no step); on failure the document is as it was.
    pub fn edit<T>(&mut self, f: impl FnOnce(&mut Document) -> Result<T, EditError>) -> Result<T, EditError> {
        let before = self.doc.clone();
        match f(&mut self.doc) {
            Ok(v) => {
                if self.doc != before {
                    self.push(before);
                }
                Ok(v)
            }
            Err(e) => {
                self.doc = before;
                Err(e)
            }
        }
    }

    /// Marks the start of a continuous edit (a drag): the current version becomes one undo
    /// step, and the following [`edit_in_place`](Self::edit_in_place) calls add none.
    pub fn checkpoint(&mut self) {
        let before = self.doc.clone();
        self.push(before);
    }

    /// Applies edit `f` without a new undo step (the steps of a drag after its
    /// [`checkpoint`](Self::checkpoint)); on failure the document is as it was.
    pub fn edit_in_place<T>(&mut self, f: impl FnOnce(&mut Document) -> Result<T, EditError>) -> Result<T, EditError> {
        let before = self.doc.clone();
        f(&mut self.doc).inspect_err(|_| self.doc = before)
    }

    /// Drops the newest undo step if the document equals it (a drag that moved nothing).
    pub fn drop_empty_checkpoint(&mut self) {
        if self.undo.last() == Some(&self.doc) {
            self.undo.pop();
        }
    }

    /// Replaces the document (a file opened, a scenario loaded): undoable.
    pub fn replace(&mut self, doc: Document) {
        let before = std::mem::replace(&mut self.doc, doc);
        self.push(before);
    }

    fn push(&mut self, before: Document) {
        self.undo.push(before);
        if self.undo.len() > UNDO_DEPTH {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Restores the version before the last edit; false when there is none.
    pub fn undo(&mut self) -> bool {
        match self.undo.pop() {
            Some(d) => {
                self.redo.push(std::mem::replace(&mut self.doc, d));
                true
            }
            None => false,
        }
    }

    /// Re-applies the last undone edit; false when there is none.
    pub fn redo(&mut self) -> bool {
        match self.redo.pop() {
            Some(d) => {
                self.undo.push(std::mem::replace(&mut self.doc, d));
                true
            }
            None => false,
        }
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is an undone edit to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}
