from rig_nodes.cli.main import main

raise SystemExit(main())
