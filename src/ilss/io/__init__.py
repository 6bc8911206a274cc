"""File formats: the original program's files (3DA animation, parameter file), ParaView export."""
