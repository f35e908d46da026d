"""This paper's artifacts: their averaging rules, fit windows and statistics."""
