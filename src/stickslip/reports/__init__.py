"""The reports of a run: Markdown and HTML documents built from the analysis results."""
