name: v
drive: hover
