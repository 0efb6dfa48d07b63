# fbsched::launch: deployment parsing and the process supervisor (in progress).
