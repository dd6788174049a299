/PROG  GOLDEN
/ATTR
OWNER		= MNEDITOR;
COMMENT		= "mimic: golden";
PROG_SIZE	= 0;
CREATE		= DATE 26-12-15  TIME 00:00:00;
MODIFIED	= DATE 26-12-15  TIME 00:00:00;
FILE_NAME	= ;
VERSION		= 0;
LINE_COUNT	= 19;
MEMORY_SIZE	= 0;
PROTECT		= READ_WRITE;
TCD:  STACK_SIZE	= 0,
      TASK_PRIORITY	= 50,
      TIME_SLICE	= 0,
      BUSY_LAMP_OFF	= 0,
      ABORT_REQUEST	= 0,
      PAUSE_REQUEST	= 0;
DEFAULT_GROUP	= 1,*,*,*,*;
CONTROL_CODE	= 00000000 00000000;
/MN
   1:  UFRAME_NUM=0 ;
   2:  UTOOL_NUM=1 ;
   3:L P[1] 250mm/sec FINE ;
   4:  DO[1]=ON ;
   5:L P[2] 220mm/sec CNT30 ;
   6:L P[3] 243mm/sec CNT27 ;
   7:L P[4] 266mm/sec CNT18 ;
   8:L P[5] 289mm/sec CNT9 ;
   9:L P[6] 310mm/sec CNT3 ;
  10:L P[7] 329mm/sec CNT12 DB 1.0mm,DO[1]=OFF ;
  11:  DO[1]=ON ;
  12:L P[8] 347mm/sec CNT9 ;
  13:L P[9] 362mm/sec CNT19 ;
  14:L P[10] 376mm/sec CNT27 ;
  15:L P[11] 386mm/sec CNT30 ;
  16:L P[12] 394mm/sec CNT27 ;
  17:L P[13] 399mm/sec FINE ;
  18:  DO[1]=OFF ;
  19:  WAIT   0.25(sec) ;
/POS
P[1]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =  1200.000  mm,	Y =     0.000  mm,	Z =   350.000  mm,
	W =   180.000 deg,	P =     0.000 deg,	R =     0.000 deg
};
P[2]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =   750.000  mm,	Y =  -400.000  mm,	Z =   150.000  mm,
	W =   180.000 deg,	P =    22.918 deg,	R =     0.000 deg
};
P[3]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =   930.000  mm,	Y =  -400.000  mm,	Z =   195.171  mm,
	W =   180.000 deg,	P =    22.415 deg,	R =    12.431 deg
};
P[4]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =  1110.000  mm,	Y =  -400.000  mm,	Z =   224.563  mm,
	W =   180.000 deg,	P =    20.926 deg,	R =    23.180 deg
};
P[5]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =  1290.000  mm,	Y =  -400.000  mm,	Z =   227.908  mm,
	W =   180.000 deg,	P =    18.519 deg,	R =    30.792 deg
};
P[6]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =  1470.000  mm,	Y =  -400.000  mm,	Z =   204.037  mm,
	W =   180.000 deg,	P =    15.297 deg,	R =    34.236 deg
};
P[7]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =  1650.000  mm,	Y =  -400.000  mm,	Z =   161.290  mm,
	W =     0.000 deg,	P =    90.000 deg,	R =     0.000 deg
};
P[8]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =  1650.000  mm,	Y =   400.000  mm,	Z =   217.318  mm,
	W =   180.000 deg,	P =     7.009 deg,	R =    27.384 deg
};
P[9]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =  1470.000  mm,	Y =   400.000  mm,	Z =   229.966  mm,
	W =   180.000 deg,	P =     2.306 deg,	R =    18.015 deg
};
P[10]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =  1290.000  mm,	Y =   400.000  mm,	Z =   214.680  mm,
	W =   180.000 deg,	P =    -2.498 deg,	R =     6.208 deg
};
P[11]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =  1110.000  mm,	Y =   400.000  mm,	Z =   176.799  mm,
	W =   180.000 deg,	P =    -7.192 deg,	R =    -6.439 deg
};
P[12]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =   930.000  mm,	Y =   400.000  mm,	Z =   129.557  mm,
	W =   180.000 deg,	P =   -11.570 deg,	R =   -18.214 deg
};
P[13]{
   GP1:
	UF : 0, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =   750.000  mm,	Y =   400.000  mm,	Z =    89.456  mm,
	W =   180.000 deg,	P =   -15.440 deg,	R =   -27.525 deg
};
/END
