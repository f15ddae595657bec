from rdsl.cli import main

raise SystemExit(main())
