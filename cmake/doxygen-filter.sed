# Doxygen's input filter for the headers' plain // comments (cmake/Docs.cmake): a comment line
# is a description (///), a comment after a member's declaration the member's own (///<).
s|^\([[:space:]]*\)// |\1/// |
s|\([;,{]\)\([[:space:]]*\)// |\1\2///< |
