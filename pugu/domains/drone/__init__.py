"""pugu."""
