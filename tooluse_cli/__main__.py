from tooluse_cli.cli import main

main()
