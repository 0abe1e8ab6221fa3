"""Recording simulator episodes as LeRobotDatasets and deriving the intent labels from them.

`ur5hrc-record` (record.py) runs the scripted expert and human and writes a LeRobotDataset v3;
`ur5hrc-annotate` (annotate.py) derives the `intent.*` labels from the recorded 100 Hz windows of any
dataset with the history features, a real UR5's included. The recorder uses the same label function.
"""
