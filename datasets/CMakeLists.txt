# Readers, window builder and simulator land here (see README.md).
