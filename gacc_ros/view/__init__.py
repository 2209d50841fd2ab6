"""The live view: a Foxglove WebSocket server (foxglove-sdk) fed by a bag or a running
evolution's recorder, with no ROS (docs/view.md). The only package that imports the SDK."""
