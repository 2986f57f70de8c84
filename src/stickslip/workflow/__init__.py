"""What only the rules and the command line use: configuration, planning, the console, benchmarks."""
