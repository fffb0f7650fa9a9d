<library path="lib/libedgeloc_nodelets"></library>
