# libFuzzer targets and their regression replays (issue 5): being written.
