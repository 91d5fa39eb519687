# expect: alias-bomb.yaml
name: &a [&b [x,x,x,x,x,x,x,x,x], *b, *b, *b, *b, *b, *b, *b, *b]
lol2: &c [*a,*a,*a,*a,*a,*a,*a,*a,*a]
lol3: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c]
lol4: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d]
lol5: &f [*e,*e,*e,*e,*e,*e,*e,*e,*e]
lol6: &g [*f,*f,*f,*f,*f,*f,*f,*f,*f]
lol7: [*g,*g,*g,*g,*g,*g,*g,*g,*g]
