from rdsl.cli import console_main

console_main()
