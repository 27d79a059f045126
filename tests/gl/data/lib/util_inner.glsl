float inner() { return 0.5; }
