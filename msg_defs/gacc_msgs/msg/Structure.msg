# A structure under construction in the construction zone (paper 3.2, tables 2-3).
uint32 structure_id        # structure index in this epoch
uint32[] block_ids         # BlockState.block_id of its blocks, in placement order
uint8[] block_types        # BlockState.TYPE_* of those blocks, same order
uint32 correct             # blocks placed in the correct sequence of the construction schema
uint32 required            # blocks the construction schema needs for a complete structure
bool complete              # true when correct == required
