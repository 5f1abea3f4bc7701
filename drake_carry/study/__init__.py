"""The human-human study: its data (loading, the embedded copy), analysis and trajectory
distances."""
