"""The ``rigtwin`` command line: one module per verb in :mod:`rig_nodes.cli.verbs` (its arguments
and its body), the dispatch in :mod:`rig_nodes.cli.main`, text formatting in :mod:`rig_nodes.cli.text`."""
