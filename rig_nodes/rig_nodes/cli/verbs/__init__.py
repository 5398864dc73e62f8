"""One module per ``rigtwin`` verb: ``NAME``, ``HELP``, ``add_arguments(parser)``, ``run(args)``."""
