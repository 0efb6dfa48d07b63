# fbsched-launch (in progress).
