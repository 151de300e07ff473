"""The knowledge language: spans, reader, syntax records, builder and printer."""
