//! Markdown rendering of a replay (to be written with the documentation issue).
